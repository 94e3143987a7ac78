// Compiled into every executable of a sanitizer build (WIP_SANITIZE). CLN, the number library under
// GiNaC, allocates in its static initialisers and keeps those blocks until exit; LeakSanitizer would
// report them at the end of every program that loads it. Leaks anywhere else are still reported.
extern "C" const char* __lsan_default_suppressions() { return "leak:libcln.so\nleak:libginac.so\n"; }
// Without the "Suppressions used" summary, which would add lines to every program's stderr.
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
