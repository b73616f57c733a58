// The report page's script (web/src bundled by esbuild; CMake passes the bundle's path),
// embedded in the library so that the executable alone can write report.html.
#include "report/report.hpp"

__asm__(
    ".section .rodata\n"
    ".balign 16\n"
    ".global rvmedial_report_script_begin\n"
    "rvmedial_report_script_begin:\n"
    ".incbin \"" RVMEDIAL_REPORT_SCRIPT
    "\"\n"
    ".global rvmedial_report_script_end\n"
    "rvmedial_report_script_end:\n"
    ".byte 0\n"
    ".previous\n");

extern "C" const char rvmedial_report_script_begin[];
extern "C" const char rvmedial_report_script_end[];

namespace rvmedial {

std::string report_script() {
  return {rvmedial_report_script_begin, rvmedial_report_script_end};
}

}  // namespace rvmedial
