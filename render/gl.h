#pragma once
// The OpenGL API for render/: core-profile entry points with prototypes. Every GL context backend
// (OSMesa today) exports these symbols directly, so no loader library is needed (DESIGN.md §6).
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>
