// Where the command's own messages go. Libraries print to the process's stderr themselves
// (niftilib's "** ERROR: nifti_convert_nhdr2nim: bad dim[1]", MetaIO's "DimSize required and
// not defined.", GDCM's file/line dumps) before we can turn their failure into an error of
// ours, so the command keeps the terminal's stderr for itself and points file descriptor 2,
// which those libraries write to, at /dev/null. Their failures still reach the user: as
// exceptions, which become our message naming the file.
#pragma once
#include <cstdio>
#include <ostream>

namespace rvmedial::cli {

// Call first in main(). Takes a duplicate of stderr for the command's messages and points fd 2
// at /dev/null; with RVMEDIAL_LIBRARY_MESSAGES=1 in the environment fd 2 is left alone (for
// debugging, and for sanitizer reports), and both go to the terminal.
void claim_stderr();

// The command's own stderr (stdio and iostream views of it). Before claim_stderr(): stderr.
std::FILE* user_stderr();
std::ostream& user_err();

}  // namespace rvmedial::cli
