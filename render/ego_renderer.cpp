#include "render/ego_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>

#include "render/camera.h"
#include "render/gl.h"
#include "render/gl_context.h"
#include "render/gl_util.h"
#include "render/ground_textures.h"
#include "render/meshes.h"
#include "render/person_figure.h"
#include "render/shaders.h"
#include "common/rng.h"

namespace socnav::render {
namespace {

constexpr int kMaxCachedMaps = 4;
constexpr float kNoiseAmplitude = 0.03f;  // peak sensor noise, 0..1 units (~3/255 std dev)
constexpr double kExposureSigma = 0.12;   // log-gain std dev of the exposure jitter

// Per-instance data of the instanced program (shaders::instanced_vertex).
struct Instance {
  float model[16];   // column-major
  float normal[9];   // column-major inverse transpose of the model's linear part
  float colour[4];   // albedo rgb, material
  std::uint32_t id;
};
static_assert(sizeof(Instance) == 30 * 4, "Instance must be tightly packed");

struct GpuMesh {
  GLuint vao = 0, vertices = 0, indices = 0;
  GLsizei index_count = 0;
};

struct CachedScene {
  std::uint64_t fingerprint = 0;
  long last_used = 0;
  GLuint vao = 0, buffer = 0;
  GLsizei ground_vertices = 0, solid_vertices = 0;
};

struct Lighting {
  Eigen::Vector3f light, sky_ambient, ground_ambient, sun, fog_colour;
  float fog_distance;
};

const Lighting kOutdoor = {Eigen::Vector3f(0.35f, 0.45f, 0.82f).normalized(),
                           {0.62f, 0.64f, 0.68f},
                           {0.42f, 0.40f, 0.38f},
                           {0.52f, 0.50f, 0.46f},
                           {0.80f, 0.85f, 0.90f},
                           140.0f};
const Lighting kIndoor = {Eigen::Vector3f(0.15f, 0.1f, 1.0f).normalized(),
                          {0.72f, 0.72f, 0.70f},
                          {0.48f, 0.47f, 0.45f},
                          {0.30f, 0.30f, 0.29f},
                          {0, 0, 0},
                          0.0f};
const Eigen::Vector3f kHorizon(0.80f, 0.85f, 0.90f);
const Eigen::Vector3f kZenith(0.36f, 0.55f, 0.82f);

void set_vec3(GLuint program, const char* name, const Eigen::Vector3f& v) {
  glUniform3f(glGetUniformLocation(program, name), v.x(), v.y(), v.z());
}

Instance make_instance(const FigurePart& part, int person_id, bool shadow) {
  Instance in{};
  std::memcpy(in.model, part.model.matrix().data(), sizeof in.model);
  Eigen::Matrix3f normal = part.model.linear().inverse().transpose();
  std::memcpy(in.normal, normal.data(), sizeof in.normal);
  in.colour[0] = part.colour.r / 255.0f;
  in.colour[1] = part.colour.g / 255.0f;
  in.colour[2] = part.colour.b / 255.0f;
  in.colour[3] = static_cast<float>(static_cast<int>(Material::kPlain));
  in.id = shadow ? kBackgroundId : static_cast<std::uint32_t>(kPersonIdBase + person_id);
  return in;
}

// Whether a sphere (world centre, radius) can be seen by the camera.
bool in_view(const Camera& cam, const Eigen::Vector3f& centre, float radius) {
  Eigen::Vector3f c = cam.to_camera(centre);
  if (c.z() < kNearPlane - radius || c.z() > kFarPlane + radius) return false;
  const float sx = std::sqrt(1 + cam.tan_half_hfov * cam.tan_half_hfov);
  const float sy = std::sqrt(1 + cam.tan_half_vfov * cam.tan_half_vfov);
  return std::abs(c.x()) - c.z() * cam.tan_half_hfov <= radius * sx &&
         std::abs(c.y()) - c.z() * cam.tan_half_vfov <= radius * sy;
}

}  // namespace

struct EgoRenderer::Impl {
  // Programs of one noise variant (index 0 without sensor noise, 1 with).
  struct Programs {
    GLuint ground = 0, lit_static = 0, lit_instanced = 0, shadow = 0;
  };
  std::unique_ptr<GlContext> context;
  std::array<Programs, 2> programs;
  GLuint ground_tex = 0;
  std::array<GpuMesh, kMeshKinds> meshes;
  GLuint instance_buffer = 0;
  size_t instance_capacity = 0;  // instances the buffer holds
  GLuint fbo = 0, colour_rb = 0, id_rb = 0, depth_rb = 0;
  int fbo_width = 0, fbo_height = 0;
  std::vector<CachedScene> scenes;
  long frame_counter = 0;
  // Scratch kept between frames (no per-frame allocation).
  std::vector<FigurePart> parts;
  std::vector<std::pair<float, size_t>> order;
  std::array<std::vector<Instance>, kMeshKinds> instances;
  std::vector<Instance> packed;
  std::vector<std::uint8_t> rgba;
  std::vector<std::uint16_t> ids_raw;
  std::vector<float> depth_raw;

  Impl() {
    context = GlContext::create();
    upload_ground_textures();
    glGenBuffers(1, &instance_buffer);
    for (int k = 0; k < kMeshKinds; ++k) upload_mesh(static_cast<MeshKind>(k));
    check_gl("renderer setup");
  }

  ~Impl() {
    // The context owns every GL object; destroying it frees them.
    context.reset();
  }

  const Programs& programs_for(bool noise) {
    Programs& p = programs[noise ? 1 : 0];
    if (p.ground) return p;
    p.ground = link_program("ground", shaders::static_vertex(), shaders::ground_fragment(noise));
    p.lit_static = link_program("lit static", shaders::static_vertex(), shaders::lit_fragment(noise));
    p.lit_instanced =
        link_program("lit instanced", shaders::instanced_vertex(), shaders::lit_fragment(noise));
    p.shadow = link_program("shadow", shaders::instanced_vertex(), shaders::shadow_fragment());
    glUseProgram(p.ground);
    glUniform1i(glGetUniformLocation(p.ground, "u_ground"), 0);
    return p;
  }

  void upload_ground_textures() {
    glGenTextures(1, &ground_tex);
    glBindTexture(GL_TEXTURE_2D_ARRAY, ground_tex);
    const int n = kGroundTextureSize;
    glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_RGB8, n, n, kSurfaceCount, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 nullptr);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (int layer = 0; layer < kSurfaceCount; ++layer) {
      std::vector<std::uint8_t> texels = ground_texture(static_cast<sim::Surface>(layer), n);
      glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, layer, n, n, 1, GL_RGB, GL_UNSIGNED_BYTE,
                      texels.data());
    }
    glGenerateMipmap(GL_TEXTURE_2D_ARRAY);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_REPEAT);
  }

  void upload_mesh(MeshKind kind) {
    Mesh mesh = make_mesh(kind);
    GpuMesh& g = meshes[static_cast<int>(kind)];
    glGenVertexArrays(1, &g.vao);
    glBindVertexArray(g.vao);
    glGenBuffers(1, &g.vertices);
    glBindBuffer(GL_ARRAY_BUFFER, g.vertices);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(float)),
                 mesh.vertices.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<void*>(3 * sizeof(float)));
    glGenBuffers(1, &g.indices);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.indices);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                 mesh.indices.data(), GL_STATIC_DRAW);
    g.index_count = static_cast<GLsizei>(mesh.indices.size());
    glBindVertexArray(0);
  }

  // Points the per-instance attributes of `mesh`'s VAO at instance `first` of the buffer.
  void bind_instances(const GpuMesh& mesh, size_t first) {
    glBindVertexArray(mesh.vao);
    glBindBuffer(GL_ARRAY_BUFFER, instance_buffer);
    const size_t base = first * sizeof(Instance);
    auto at = [&](size_t offset) { return reinterpret_cast<void*>(base + offset); };
    for (int c = 0; c < 4; ++c) {
      glEnableVertexAttribArray(2 + c);
      glVertexAttribPointer(2 + c, 4, GL_FLOAT, GL_FALSE, sizeof(Instance),
                            at(offsetof(Instance, model) + c * 4 * sizeof(float)));
      glVertexAttribDivisor(2 + c, 1);
    }
    for (int c = 0; c < 3; ++c) {
      glEnableVertexAttribArray(6 + c);
      glVertexAttribPointer(6 + c, 3, GL_FLOAT, GL_FALSE, sizeof(Instance),
                            at(offsetof(Instance, normal) + c * 3 * sizeof(float)));
      glVertexAttribDivisor(6 + c, 1);
    }
    glEnableVertexAttribArray(9);
    glVertexAttribPointer(9, 4, GL_FLOAT, GL_FALSE, sizeof(Instance), at(offsetof(Instance, colour)));
    glVertexAttribDivisor(9, 1);
    glEnableVertexAttribArray(10);
    glVertexAttribIPointer(10, 1, GL_UNSIGNED_INT, sizeof(Instance), at(offsetof(Instance, id)));
    glVertexAttribDivisor(10, 1);
  }

  void ensure_framebuffer(int width, int height) {
    if (fbo && width == fbo_width && height == fbo_height) return;
    if (fbo) {
      glDeleteFramebuffers(1, &fbo);
      GLuint rbs[3] = {colour_rb, id_rb, depth_rb};
      glDeleteRenderbuffers(3, rbs);
    }
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    auto storage = [&](GLuint& rb, GLenum format, GLenum attachment) {
      glGenRenderbuffers(1, &rb);
      glBindRenderbuffer(GL_RENDERBUFFER, rb);
      glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, rb);
    };
    storage(colour_rb, GL_RGBA8, GL_COLOR_ATTACHMENT0);
    storage(id_rb, GL_R16UI, GL_COLOR_ATTACHMENT1);
    // 24-bit depth: 1 mm resolution at 30 m, 1 cm at 100 m; half the bytes of 32F + stencil.
    storage(depth_rb, GL_DEPTH24_STENCIL8, GL_DEPTH_STENCIL_ATTACHMENT);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("render: framebuffer " + std::to_string(width) + "x" +
                               std::to_string(height) + " is incomplete");
    }
    fbo_width = width;
    fbo_height = height;
  }

  const CachedScene& scene_for(const sim::StaticMap& map) {
    const std::uint64_t fp = map_fingerprint(map);
    ++frame_counter;
    for (auto& s : scenes) {
      if (s.fingerprint == fp) {
        s.last_used = frame_counter;
        return s;
      }
    }
    if (static_cast<int>(scenes.size()) >= kMaxCachedMaps) {
      auto oldest = std::min_element(scenes.begin(), scenes.end(), [](const auto& a, const auto& b) {
        return a.last_used < b.last_used;
      });
      glDeleteBuffers(1, &oldest->buffer);
      glDeleteVertexArrays(1, &oldest->vao);
      scenes.erase(oldest);
    }
    SceneGeometry geometry = build_scene_geometry(map);
    CachedScene s;
    s.fingerprint = fp;
    s.last_used = frame_counter;
    s.ground_vertices = static_cast<GLsizei>(geometry.ground.size());
    s.solid_vertices = static_cast<GLsizei>(geometry.solids.size());
    std::vector<StaticVertex> all = std::move(geometry.ground);
    all.insert(all.end(), geometry.solids.begin(), geometry.solids.end());
    glGenVertexArrays(1, &s.vao);
    glBindVertexArray(s.vao);
    glGenBuffers(1, &s.buffer);
    glBindBuffer(GL_ARRAY_BUFFER, s.buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(all.size() * sizeof(StaticVertex)),
                 all.data(), GL_STATIC_DRAW);
    auto attrib = [](GLuint loc, int n, size_t offset) {
      glEnableVertexAttribArray(loc);
      glVertexAttribPointer(loc, n, GL_FLOAT, GL_FALSE, sizeof(StaticVertex),
                            reinterpret_cast<void*>(offset));
    };
    attrib(0, 3, offsetof(StaticVertex, position));
    attrib(1, 3, offsetof(StaticVertex, normal));
    attrib(2, 3, offsetof(StaticVertex, colour));
    attrib(3, 2, offsetof(StaticVertex, uv));
    attrib(4, 1, offsetof(StaticVertex, material));
    glEnableVertexAttribArray(5);
    glVertexAttribIPointer(5, 1, GL_UNSIGNED_INT, sizeof(StaticVertex),
                           reinterpret_cast<void*>(offsetof(StaticVertex, id)));
    glBindVertexArray(0);
    scenes.push_back(s);
    return scenes.back();
  }

  // Figures of the people the camera can see, grouped by mesh; shadows go to kDisc.
  void collect_people(const sim::Snapshot& snap, const Camera& cam) {
    for (auto& v : instances) v.clear();
    const sim::PersonAttributes fallback;
    // Near to far, so the depth test rejects hidden pixels early.
    order.clear();
    for (size_t i = 0; i < snap.people.size(); ++i) {
      const Eigen::Vector3f p(static_cast<float>(snap.people[i].position.x()),
                              static_cast<float>(snap.people[i].position.y()), 0.0f);
      order.emplace_back(cam.to_camera(p).z(), i);
    }
    std::sort(order.begin(), order.end());
    for (const auto& [distance, i] : order) {
      const sim::PersonState& p = snap.people[i];
      if (!p.active) continue;
      if (p.id < 0 || p.id > kMaxPersonId) {
        throw std::length_error("render: person id " + std::to_string(p.id) +
                                " does not fit the id image (max " +
                                std::to_string(kMaxPersonId) + ")");
      }
      const sim::PersonAttributes& a =
          i < snap.attributes.size() ? snap.attributes[i] : fallback;
      const float h = static_cast<float>(a.height);
      Eigen::Vector3f centre(static_cast<float>(p.position.x()), static_cast<float>(p.position.y()),
                             0.5f * h);
      if (!in_view(cam, centre, 0.5f * h + 0.35f)) continue;
      const float z = std::max(cam.to_camera(centre).z(), kNearPlane);
      const float pixels = h * 0.5f * static_cast<float>(cam.height) / (cam.tan_half_vfov * z);
      parts.clear();
      append_figure(p, a, detail_for_height(pixels), parts);
      for (const auto& part : parts)
        instances[static_cast<int>(part.mesh)].push_back(make_instance(part, p.id, false));
      FigurePart shadow;
      shadow.mesh = MeshKind::kDisc;
      const float r = static_cast<float>(a.radius) * 1.5f;
      shadow.model = Eigen::Translation3f(centre.x(), centre.y(), 0.01f) * Eigen::Scaling(r, r, 1.0f);
      instances[static_cast<int>(MeshKind::kDisc)].push_back(make_instance(shadow, p.id, true));
    }
  }

  EgoFrame render(const sim::Snapshot& snap, const scenarios::Scenario& scenario,
                  const EgoOptions& options) {
    context->make_current();
    const scenarios::CameraSpec& spec = options.camera ? *options.camera : scenario.robot.camera;
    const Camera cam = make_camera(snap.robot.pose, spec);
    const int w = cam.width, h = cam.height;
    ensure_framebuffer(w, h);
    const CachedScene& scene = scene_for(scenario.map);
    collect_people(snap, cam);

    // Upload all instances, grouped by mesh.
    packed.clear();
    std::array<size_t, kMeshKinds> first{};
    for (int k = 0; k < kMeshKinds; ++k) {
      first[k] = packed.size();
      packed.insert(packed.end(), instances[k].begin(), instances[k].end());
    }
    glBindBuffer(GL_ARRAY_BUFFER, instance_buffer);
    if (packed.size() > instance_capacity) {
      instance_capacity = std::max<size_t>(packed.size() * 2, 1024);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(instance_capacity * sizeof(Instance)),
                   nullptr, GL_STREAM_DRAW);
    }
    if (!packed.empty()) {
      glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(packed.size() * sizeof(Instance)),
                      packed.data());
    }

    // Noise and exposure for this frame, from the seed alone.
    float exposure = 1.0f, noise_amp = 0.0f;
    std::uint64_t seed_bits = 0;
    if (spec.noise) {
      Rng rng(derive_seed(options.noise_seed, "camera"));
      exposure = static_cast<float>(std::clamp(std::exp(rng.normal(0, kExposureSigma)), 0.7, 1.4));
      noise_amp = kNoiseAmplitude;
      seed_bits = rng.next_u64();
    }
    const Programs& prog = programs_for(spec.noise);
    const bool indoor = scenario.map.indoor;
    const Lighting& light = indoor ? kIndoor : kOutdoor;
    const Eigen::Matrix4f view_proj = cam.projection() * cam.view();
    auto use = [&](GLuint program) {
      glUseProgram(program);
      glUniform1f(glGetUniformLocation(program, "u_exposure"), exposure);
      glUniform1f(glGetUniformLocation(program, "u_noise_amp"), noise_amp);
      glUniform2ui(glGetUniformLocation(program, "u_seed"), static_cast<GLuint>(seed_bits),
                   static_cast<GLuint>(seed_bits >> 32));
      glUniformMatrix4fv(glGetUniformLocation(program, "u_view_proj"), 1, GL_FALSE, view_proj.data());
      set_vec3(program, "u_fog_colour", light.fog_colour);
      glUniform1f(glGetUniformLocation(program, "u_fog_distance"), light.fog_distance);
      set_vec3(program, "u_light", light.light);
      set_vec3(program, "u_sky_ambient", light.sky_ambient);
      set_vec3(program, "u_ground_ambient", light.ground_ambient);
      set_vec3(program, "u_sun", light.sun);
    };

    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, w, h);
    const GLenum both[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(options.ids ? 2 : 1, both);
    // Indoors: dark grey beyond the map. Outdoors: alpha 0 marks the pixels nothing covered,
    // which read_back fills with the sky (a full-screen sky pass costs as much as the ground).
    const GLfloat indoor_clear[4] = {0.18f, 0.18f, 0.19f, 1.0f}, sky_clear[4] = {0, 0, 0, 0};
    glClearBufferfv(GL_COLOR, 0, indoor ? indoor_clear : sky_clear);
    if (options.ids) {
      const GLuint zero[4] = {0, 0, 0, 0};
      glClearBufferuiv(GL_COLOR, 1, zero);
    }
    glDepthMask(GL_TRUE);
    glStencilMask(0xff);
    glClearBufferfi(GL_DEPTH_STENCIL, 0, 1.0f, 0);
    glDisable(GL_BLEND);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);

    // Occluders first, nearest first, so hidden ground pixels are never shaded.
    const int disc = static_cast<int>(MeshKind::kDisc);
    use(prog.lit_instanced);
    for (int k = 0; k < kMeshKinds; ++k) {
      if (k == disc || instances[k].empty()) continue;
      bind_instances(meshes[k], first[k]);
      glDrawElementsInstanced(GL_TRIANGLES, meshes[k].index_count, GL_UNSIGNED_INT, nullptr,
                              static_cast<GLsizei>(instances[k].size()));
    }
    glBindVertexArray(scene.vao);
    if (scene.solid_vertices > 0) {
      use(prog.lit_static);
      glDrawArrays(GL_TRIANGLES, scene.ground_vertices, scene.solid_vertices);
    }
    // Ground layers are coplanar and stored topmost first: the stencil lets the first layer
    // that reaches a pixel keep it.
    use(prog.ground);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D_ARRAY, ground_tex);
    const Eigen::Vector3f up_light =
        light.sky_ambient + light.sun * std::max(0.0f, light.light.z());
    set_vec3(prog.ground, "u_ground_light", up_light);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_EQUAL, 0, 0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    glDrawArrays(GL_TRIANGLES, 0, scene.ground_vertices);
    glDisable(GL_STENCIL_TEST);

    glDepthMask(GL_FALSE);
    glDepthFunc(GL_LEQUAL);
    if (!instances[disc].empty()) {  // blob shadows: blended onto the ground, no id write
      use(prog.shadow);
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      if (options.ids) glColorMaski(1, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      bind_instances(meshes[disc], first[disc]);
      glDrawElementsInstanced(GL_TRIANGLES, meshes[disc].index_count, GL_UNSIGNED_INT, nullptr,
                              static_cast<GLsizei>(instances[disc].size()));
      if (options.ids) glColorMaski(1, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      glDisable(GL_BLEND);
    }
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glBindVertexArray(0);
    check_gl("egocentric frame");
    Sky sky;
    if (!indoor) sky = make_sky(cam, exposure, noise_amp, seed_bits);
    return read_back(w, h, options, sky);
  }

  // The sky behind everything outdoors: a horizon-to-zenith gradient by the elevation of the
  // ray through each row's centre (the camera never rolls), with the frame's exposure and noise.
  struct Sky {
    bool enabled = false;
    std::vector<std::array<float, 3>> rows;  // (H) colour, 0..255
    float noise = 0;                         // peak noise, 0..255
    std::uint64_t seed = 0;
  };

  static Sky make_sky(const Camera& cam, float exposure, float noise_amp, std::uint64_t seed) {
    Sky sky;
    sky.enabled = true;
    sky.noise = 255.0f * noise_amp;
    sky.seed = seed;
    sky.rows.resize(cam.height);
    for (int y = 0; y < cam.height; ++y) {
      const float ndc_y = 1.0f - 2.0f * (static_cast<float>(y) + 0.5f) / static_cast<float>(cam.height);
      const Eigen::Vector3f ray = (cam.forward + ndc_y * cam.tan_half_vfov * cam.up).normalized();
      const float t = std::pow(std::max(ray.z(), 0.0f), 0.55f);
      const Eigen::Vector3f c = 255.0f * exposure * (kHorizon + t * (kZenith - kHorizon));
      sky.rows[y] = {c.x(), c.y(), c.z()};
    }
    return sky;
  }

  static std::uint8_t sky_byte(float v) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
  }

  EgoFrame read_back(int w, int h, const EgoOptions& options, const Sky& sky) {
    EgoFrame frame;
    const size_t n = static_cast<size_t>(w) * h;
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    rgba.resize(n * 4);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    frame.rgb.width = w;
    frame.rgb.height = h;
    frame.rgb.rgb.resize(n * 3);
    for (int y = 0; y < h; ++y) {  // GL rows go bottom-up
      const std::uint8_t* src = &rgba[static_cast<size_t>(h - 1 - y) * w * 4];
      std::uint8_t* dst = &frame.rgb.rgb[static_cast<size_t>(y) * w * 3];
      for (int x = 0; x < w; ++x) {
        if (sky.enabled && src[4 * x + 3] == 0) {
          const auto& c = sky.rows[y];
          if (sky.noise > 0) {  // triangular noise per channel, like the shaders' finish()
            std::uint64_t r = mix64(sky.seed ^ (static_cast<std::uint64_t>(y) * w + x));
            for (int k = 0; k < 3; ++k, r >>= 21) {
              const float u = static_cast<float>(r & 0x3ff) / 1023.0f +
                              static_cast<float>((r >> 10) & 0x3ff) / 1023.0f - 1.0f;
              dst[3 * x + k] = sky_byte(c[k] + sky.noise * u);
            }
          } else {
            dst[3 * x] = sky_byte(c[0]);
            dst[3 * x + 1] = sky_byte(c[1]);
            dst[3 * x + 2] = sky_byte(c[2]);
          }
          continue;
        }
        dst[3 * x] = src[4 * x];
        dst[3 * x + 1] = src[4 * x + 1];
        dst[3 * x + 2] = src[4 * x + 2];
      }
    }
    if (options.ids) {
      glReadBuffer(GL_COLOR_ATTACHMENT1);
      ids_raw.resize(n);
      glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_SHORT, ids_raw.data());
      frame.ids.resize(n);
      for (int y = 0; y < h; ++y)
        std::memcpy(&frame.ids[static_cast<size_t>(y) * w], &ids_raw[static_cast<size_t>(h - 1 - y) * w],
                    w * sizeof(std::uint16_t));
    }
    if (options.depth) {
      depth_raw.resize(n);
      glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, depth_raw.data());
      frame.depth.resize(n);
      const float near = kNearPlane, far = kFarPlane;
      for (int y = 0; y < h; ++y) {
        const float* src = &depth_raw[static_cast<size_t>(h - 1 - y) * w];
        float* dst = &frame.depth[static_cast<size_t>(y) * w];
        for (int x = 0; x < w; ++x) {
          const float d = src[x];
          if (d >= 1.0f) {
            dst[x] = std::numeric_limits<float>::infinity();
          } else {
            const float z_ndc = 2.0f * d - 1.0f;
            dst[x] = 2.0f * far * near / ((far + near) - z_ndc * (far - near));
          }
        }
      }
    }
    check_gl("read back");
    return frame;
  }
};

EgoRenderer::EgoRenderer() : impl_(std::make_unique<Impl>()) {}
EgoRenderer::~EgoRenderer() = default;

EgoFrame EgoRenderer::render(const sim::Snapshot& snapshot, const scenarios::Scenario& scenario,
                             const EgoOptions& options) {
  return impl_->render(snapshot, scenario, options);
}

std::string EgoRenderer::description() const {
  impl_->context->make_current();
  return impl_->context->description();
}

EgoRenderer& thread_renderer() {
  thread_local EgoRenderer renderer;
  return renderer;
}

EgoFrame render_ego(const sim::Snapshot& snapshot, const scenarios::Scenario& scenario,
                    const EgoOptions& options) {
  return thread_renderer().render(snapshot, scenario, options);
}

}  // namespace socnav::render
