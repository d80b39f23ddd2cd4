#pragma once
// Small helpers over raw GL: shader programs and error checks. Needs a current context.
#include <string>

#include "render/gl.h"

namespace socnav::render {

// Compiles and links a vertex + fragment program; throws std::runtime_error with the GLSL log.
GLuint link_program(const char* name, const std::string& vertex, const std::string& fragment);
// Throws std::runtime_error naming `where` when glGetError reports an error.
void check_gl(const char* where);

}  // namespace socnav::render
