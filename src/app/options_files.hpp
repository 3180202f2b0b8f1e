// The options files of a run, checked before PetscInitialize reads them:
// PETSc would stop on an unreadable file or a line it cannot parse with a
// multi-line trace; here each gets one line naming the file and the line.
#pragma once
#include <string>
#include <vector>

namespace csph {

// Checks every -options_file of argv and the files they include (readable,
// PETSc's line syntax: "-name [value]", "alias -a -b", comments after #, !
// or %). Prints "csph: error: ..." and returns false on the first problem;
// *files: every options file read (no output may overwrite one).
bool check_options_files(int argc, char **argv, std::vector<std::string> *files);

// PETSc's rule for an option name (PetscOptionsValidKey): "-" (or "--") and
// a letter, and not a number ("-1", "-inf" are values).
bool is_option_key(const std::string &token);

// The words of a line as PETSc's tokenizer sees them (spaces separate, a
// "quoted string" is one word).
std::vector<std::string> option_words(const std::string &line);

} // namespace csph
