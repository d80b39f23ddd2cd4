#include "common/outside_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "common/input_error.h"

namespace socnav {

std::string read_outside_file(const std::string& path, std::uintmax_t max_bytes) {
  auto fail = [&](const std::string& message) { throw InputError({path, 0, 0}, message); };
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail(std::string("cannot open: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) fail("is a folder, expected a file");
  if (!S_ISREG(st.st_mode)) fail("is not a regular file (a FIFO, socket or device?)");
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    fail("is " + std::to_string(st.st_size) + " bytes, more than the " + std::to_string(max_bytes) +
         " this reader accepts");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail("read failed");
  return text.str();
}

}  // namespace socnav
