// Linked into every test executable: with VISMO_TRAP_FP=1 in the environment
// the tests run with FE_INVALID, FE_DIVBYZERO and FE_OVERFLOW trapping, as in
// a host simulation built with gfortran -ffpe-trap=invalid,zero,overflow.
// Armed before main, so every thread the tests start inherits the traps. A
// fault prints the instruction's address (for addr2line or gdb) and then
// dies of SIGFPE, which fails the test.
#include <fenv.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

void report_fault(int signal, siginfo_t* info, void*) {
  char message[128];
  const int length = std::snprintf(message, sizeof message, "floating-point trap (si_code %d) at instruction %p\n",
                                   info->si_code, info->si_addr);
  if (length > 0) (void)!::write(STDERR_FILENO, message, static_cast<std::size_t>(length));
  ::signal(signal, SIG_DFL);
  ::raise(signal);
}

bool arm_traps_if_asked() {
  const char* asked = std::getenv("VISMO_TRAP_FP");
  if (asked == nullptr || std::strcmp(asked, "1") != 0) return false;
  struct sigaction action {};
  action.sa_sigaction = report_fault;
  action.sa_flags = SA_SIGINFO;
  ::sigaction(SIGFPE, &action, nullptr);
  ::feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
  return true;
}

[[maybe_unused]] const bool traps_armed = arm_traps_if_asked();

}  // namespace
