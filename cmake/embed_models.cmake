# Writes a C++ file that holds each models/<name>.yaml as a string, for the built-in arms.
# Invoked as: cmake -DOUT=file.cpp -DMODELS_DIR=dir -DNAMES=a;b -P embed_models.cmake
set(body "// Generated from models/*.yaml at build time. Do not edit.\n")
string(APPEND body "#include \"embedded_models.hpp\"\n\nnamespace tendril::host::detail {\n")
set(entries "")
foreach(name IN LISTS NAMES)
  file(READ ${MODELS_DIR}/${name}.yaml text)
  string(APPEND body "static constexpr char k_${name}[] = R\"tendril_yaml(${text})tendril_yaml\";\n")
  string(APPEND entries "    {\"${name}\", {k_${name}, sizeof(k_${name}) - 1}},\n")
endforeach()
list(LENGTH NAMES n)
string(APPEND body "const EmbeddedModel k_embedded_models[] = {\n${entries}};\n")
string(APPEND body "const unsigned k_embedded_model_count = ${n};\n}  // namespace tendril::host::detail\n")
file(WRITE ${OUT} "${body}")
