// The cohort page's script (web/src/cohort.js bundled by esbuild; CMake passes the bundle's
// path), embedded in the library as the report's is (report/bundle.cpp).
#include "cohort/cohort.hpp"

__asm__(
    ".section .rodata\n"
    ".balign 16\n"
    ".global rvmedial_cohort_script_begin\n"
    "rvmedial_cohort_script_begin:\n"
    ".incbin \"" RVMEDIAL_COHORT_SCRIPT
    "\"\n"
    ".global rvmedial_cohort_script_end\n"
    "rvmedial_cohort_script_end:\n"
    ".byte 0\n"
    ".previous\n");

extern "C" const char rvmedial_cohort_script_begin[];
extern "C" const char rvmedial_cohort_script_end[];

namespace rvmedial::cohort {

std::string cohort_script() {
  return {rvmedial_cohort_script_begin, rvmedial_cohort_script_end};
}

}  // namespace rvmedial::cohort
