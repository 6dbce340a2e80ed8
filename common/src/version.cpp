// cinemesh::version_string: what every program's --version prints.

#include "cinemesh/common/version.hpp"

namespace cinemesh {

std::string version_string(std::string_view program) {
  std::string text(program);
  text += ' ';
  text += version();
  text += " (git ";
  text += git_commit();
  text += ')';
  return text;
}

}  // namespace cinemesh
