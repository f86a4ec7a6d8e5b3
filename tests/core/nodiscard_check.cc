// Compiled (not run) by the ctest entries core/status_nodiscard_*: Status and Expected are
// [[nodiscard]], so a dropped result is diagnosed (HOTRACK_DROP_STATUS, HOTRACK_DROP_EXPECTED);
// without either, the results are used and the file compiles cleanly under -Werror (proving it
// is otherwise valid, so that the other two cannot pass on some unrelated error).
#include <hotrack/status.h>

hotrack::Status fallible() { return hotrack::ioError("x"); }
hotrack::Expected<int> fallibleValue() { return 1; }

int main() {
#if defined(HOTRACK_DROP_STATUS)
  fallible();
#elif defined(HOTRACK_DROP_EXPECTED)
  fallibleValue();
#else
  const hotrack::Status s = fallible();
  const hotrack::Expected<int> e = fallibleValue();
  (void)fallible();  // the documented way to ignore one on purpose
  (void)fallibleValue();
  return s.ok() && e.ok() ? 0 : 1;
#endif
  return 0;
}
