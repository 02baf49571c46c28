// GoogleTest main that also takes --sweep-count=N and --sweep-seed=N for the randomised sweeps.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

int main(int argc, char** argv) {
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--sweep-count=", 14) == 0) {
      setenv("TENDRIL_SWEEP_COUNT", argv[i] + 14, 1);
    } else if (std::strncmp(argv[i], "--sweep-seed=", 13) == 0) {
      setenv("TENDRIL_SWEEP_SEED", argv[i] + 13, 1);
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
