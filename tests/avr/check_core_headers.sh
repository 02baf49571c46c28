#!/usr/bin/env bash
# Compiles every header of the portable core on its own with the ATmega2560 toolchain
# (avr-g++ 5.4, C++14, no standard library, no exceptions, no RTTI). Fails naming each header
# that does not compile there.
set -u
avrgxx="$1"
core_include="$2"
flags=(-mmcu=atmega2560 -std=gnu++14 -Os -fno-exceptions -fno-rtti -Wall -Wextra -Werror
       -I "$core_include" -x c++ -fsyntax-only)
fails=0
n=0
while IFS= read -r h; do
  n=$((n + 1))
  if ! out=$(echo "#include \"$h\"" | "$avrgxx" "${flags[@]}" - 2>&1); then
    echo "FAIL: ${h#$core_include/} does not compile for the ATmega2560:"
    echo "$out" | head -n 20
    fails=$((fails + 1))
  fi
done < <(find "$core_include" -name '*.hpp' | sort)
if [ "$n" -eq 0 ]; then
  echo "FAIL: no core headers found under $core_include"
  exit 1
fi
echo "$((n - fails)) of $n core headers compile for the ATmega2560"
[ "$fails" -eq 0 ]
