#include "app/options_files.hpp"

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "app/files.hpp"

namespace csph {

bool is_option_key(const std::string &token)
{
  if (token.size() < 2 || token[0] != '-') return false;
  const std::size_t k = token[1] == '-' ? 2 : 1;
  if (k >= token.size() || !std::isalpha((unsigned char)token[k])) return false;
  char *end = nullptr;
  (void)std::strtod(token.c_str(), &end);
  return !(end != token.c_str() && *end == '\0'); // "-inf", "-nan" are numbers
}

std::vector<std::string> option_words(const std::string &line)
{
  std::vector<std::string> words;
  std::size_t k = 0;
  while (k < line.size()) {
    while (k < line.size() && std::isspace((unsigned char)line[k])) ++k;
    if (k >= line.size()) break;
    std::size_t end;
    if (line[k] == '"') {
      end = line.find('"', k + 1);
      end = end == std::string::npos ? line.size() : end + 1;
    } else {
      end = k;
      while (end < line.size() && !std::isspace((unsigned char)line[end])) ++end;
    }
    words.push_back(line.substr(k, end - k));
    k = end;
  }
  return words;
}

namespace {

bool fail(const std::string &message)
{
  std::fprintf(stderr, "csph: error: -options_file: %s\n", message.c_str());
  return false;
}

// "" if the line is one PETSc reads, else what is wrong with it.
std::string line_problem(const std::vector<std::string> &w)
{
  if (w.empty()) return "";
  const std::string shown = "'" + w[0] + (w.size() > 1 ? " " + w[1] : "") + (w.size() > 2 ? " " + w[2] : "") + "'";
  if (w[0] == "alias" || w[0] == "-alias") return w.size() > 3 ? "extra word '" + w[3] + "' in the alias line " + shown : "";
  if (w[0][0] != '-')
    return "'" + w[0] + "' is not an option (a line is '-name [value]'; comments start with #)";
  if (w.size() > 1 && is_option_key(w[1])) return "two options on one line (" + shown + "; one per line)";
  if (w.size() > 2) return "extra word '" + w[2] + "' after " + "'" + w[0] + " " + w[1] + "' (a line is '-name [value]', without '=')";
  return "";
}

bool check_file(const std::string &path, const std::string &included_from, int depth, std::vector<std::string> *files)
{
  std::ifstream f(path);
  const bool directory = is_directory(path);
  if (!f || directory)
    return fail("cannot read '" + path + "'" + (directory ? " (a directory)" : "") + (included_from.empty() ? "" : ", included from " + included_from));
  files->push_back(path);
  std::string line;
  for (int number = 1; std::getline(f, line); ++number) {
    const std::vector<std::string> w = option_words(line.substr(0, line.find_first_of("#!%")));
    const std::string problem = line_problem(w);
    if (!problem.empty()) return fail(path + " line " + std::to_string(number) + ": " + problem);
    if (w.empty() || w[0] != "-options_file" || depth >= 8) continue;
    if (w.size() < 2) return fail("needs a file name (in '" + path + "' line " + std::to_string(number) + ")");
    if (!check_file(w[1], path, depth + 1, files)) return false;
  }
  return true;
}

} // namespace

bool check_options_files(int argc, char **argv, std::vector<std::string> *files)
{
  for (int k = 1; k < argc; ++k) {
    if (std::string(argv[k]) != "-options_file") continue;
    if (k + 1 >= argc) return fail("needs a file name");
    if (!check_file(argv[k + 1], "", 0, files)) return false;
  }
  return true;
}

} // namespace csph
