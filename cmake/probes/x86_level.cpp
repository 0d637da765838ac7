// Prints the highest x86-64 micro-architecture level (1, 2 or 3) of the machine it runs on, for
// cmake/HostArch.cmake (the build machine's level, capped at 3).
#include <cstdio>

int main() {
  __builtin_cpu_init();
  int level = 1;
  if (__builtin_cpu_supports("popcnt") && __builtin_cpu_supports("sse4.2") &&
      __builtin_cpu_supports("ssse3"))
    level = 2;
  if (level == 2 && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
      __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2") &&
      __builtin_cpu_supports("f16c") && __builtin_cpu_supports("avx"))
    level = 3;
  std::printf("%d", level);
  return 0;
}
