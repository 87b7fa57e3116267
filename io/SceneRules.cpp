#include "io/SceneRules.hpp"

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <numbers>
#include <string>

#include "coupler/Scene.hpp"
#include "fluid/MemoryEstimate.hpp"
#include "fluid/Rheology.hpp"
#include "io/ConfigError.hpp"
#include "io/JsonReader.hpp"
#include "particles/CollisionModel.hpp"
#include "particles/ContactGeometry.hpp"
#include "particles/MakeShape.hpp"
#include "particles/MemoryEstimate.hpp"

namespace dlm::io {

namespace {

using particles::ParticleSpec;

std::string fmt(double x) {
  return format_number(x);
}

std::string gib(std::size_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f GiB", static_cast<double>(bytes) / (1024.0 * 1024 * 1024));
  return buf;
}

/// Where a body was defined, for messages.
std::string body_path(const SceneConfig& c, std::size_t i) {
  if (!c.bodies_file.empty())
    return "/particles/file (" + c.bodies_file + " data row " + std::to_string(i + 1) + ")";
  return "/particles/list/" + std::to_string(i);
}

/// A body's shape and pose, from the particles module's own geometry (MakeShape.hpp).
struct Body {
  std::unique_ptr<particles::Shape> shape;
  particles::Pose pose;
  double lo[2], hi[2];  ///< axis-aligned bounding box, cm
};

Body make_body(const SceneConfig& c, std::size_t i, const ParticleSpec& b) {
  Body out;
  try {
    out.shape = particles::make_shape(b);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(c.file, body_path(c, i), "shape \"" + b.shape.name + "\": " + e.what());
  }
  out.pose = {Eigen::Vector2d(b.x, b.y), b.theta};
  // Extremes along +-x, +-y: the support points of the rotated shape.
  const double ct = std::cos(b.theta), st = std::sin(b.theta);
  for (int d = 0; d < 2; ++d)
    for (int sign : {-1, 1}) {
      const Eigen::Vector2d world =
          d == 0 ? Eigen::Vector2d(sign, 0.0) : Eigen::Vector2d(0.0, sign);
      const Eigen::Vector2d body(ct * world.x() + st * world.y(), -st * world.x() + ct * world.y());
      const Eigen::Vector2d q = out.shape->support_point(body);
      const double extreme =
          (d == 0 ? b.x : b.y) + (d == 0 ? ct * q.x() - st * q.y() : st * q.x() + ct * q.y());
      (sign < 0 ? out.lo : out.hi)[d] = extreme;
    }
  return out;
}

void check_time(const SceneConfig& c) {
  const auto& t = c.scene.time;
  if (!(t.end > t.start))
    throw ConfigError(
        c.file, "/time/end",
        "must be after /time/start (start = " + fmt(t.start) + ", end = " + fmt(t.end) + ")");
  if (t.dt > t.end - t.start)
    throw ConfigError(c.file, "/time/dt", "must not exceed end - start = " + fmt(t.end - t.start));
  if ((t.end - t.start) / t.dt > 1e9)
    throw ConfigError(c.file, "/time/dt", "more than 1e9 steps from start to end");
}

/// lx/h and ly/h must be even integers: square cells of side h, pressure cells of side 2h.
void check_fluid_mesh(const SceneConfig& c) {
  const auto& f = *c.scene.fluid;
  for (const auto& [len, name] : {std::pair{f.lx, "lx"}, std::pair{f.ly, "ly"}}) {
    const double n = len / f.h;
    const double rounded = std::round(n);
    if (std::abs(n - rounded) > 1e-9 * std::max(1.0, n) || rounded < 2 ||
        static_cast<long long>(rounded) % 2 != 0)
      throw ConfigError(
          c.file, "/fluid/h",
          std::string(name) + " / h = " + fmt(len) + " / " + fmt(f.h) + " = " + fmt(n) +
              " must be an even integer (cells of side h, pressure cells of side 2h)");
  }
  for (int axis = 0; axis < 2; ++axis) {
    const double n = (axis == 0 ? f.lx : f.ly) / f.h;
    if (f.periodic[axis] && n < 6.0 - 1e-9)
      throw ConfigError(c.file, "/fluid/h",
                        std::string("a periodic direction needs at least 6 cells (3 pressure "
                                    "cells, StructuredMesh.hpp); ") +
                            (axis == 0 ? "lx" : "ly") + " / h = " + fmt(n));
  }
  if (f.time_scheme == "bdf2" && f.alpha != 1.0)
    throw ConfigError(c.file, "/fluid/alpha",
                      "time_scheme \"bdf2\" has no viscous sub-steps to share the viscosity: "
                      "alpha must be 1 and beta 0 (got alpha = " +
                          fmt(f.alpha) + "; remove both keys or set them)");
  if (std::abs(f.alpha + f.beta - 1.0) > 1e-12)
    throw ConfigError(c.file, "/fluid/beta",
                      "alpha + beta must be 1 (gamma = 1 - alpha - beta = 0 is the rigidity step "
                      "implemented, as in the seed); got alpha + beta = " +
                          fmt(f.alpha + f.beta));
}

/// A viscosity that varies with the flow has its explicit remainder in Eq. 28 only.
void check_viscosity_shares(SceneConfig& c) {
  const auto& f = *c.scene.fluid;
  if (fluid::rheology_registry().at(f.rheology.name).info.variable_viscosity && f.beta > 0.0)
    c.warnings.push_back("/fluid/beta = " + fmt(f.beta) + " with the " + f.rheology.name +
                         " rheology: its explicit remainder is in Eq. 28 only, so a steady flow "
                         "carries a splitting error O(dt beta eta / rho) (alpha = 1, beta = 0 is "
                         "exact at steady state)");
}

void check_bodies(SceneConfig& c) {
  const auto& p = *c.scene.particles;
  const auto& specs = p.bodies;
  std::vector<Body> bodies;
  bodies.reserve(specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const auto& b = specs[i];
    bodies.push_back(make_body(c, i, b));
    const Body& q = bodies.back();
    const double extent[2] = {p.lx, p.ly};
    for (int d = 0; d < 2; ++d) {
      const double centre = d == 0 ? b.x : b.y;
      if (p.periodic[d] && (centre < 0.0 || centre >= extent[d]))
        throw ConfigError(c.file, body_path(c, i),
                          std::string("centre ") + (d == 0 ? "x" : "y") + " = " + fmt(centre) +
                              " must lie in [0, " + fmt(extent[d]) +
                              ") along the periodic direction (the body may cross the seam)");
      if (!p.periodic[d] && (q.lo[d] < 0.0 || q.hi[d] > extent[d]))
        throw ConfigError(c.file, body_path(c, i),
                          b.shape.name + " at (" + fmt(b.x) + ", " + fmt(b.y) +
                              ") crosses a wall of the domain [0, " + fmt(p.lx) + "] x [0, " +
                              fmt(p.ly) + "]");
    }
    // The body's thinnest half-width about its centre: the distance to its boundary.
    const double size = -q.shape->signed_distance(Eigen::Vector2d::Zero());
    if (p.mesh_h > size)
      throw ConfigError(c.file, "/particles/mesh_h",
                        "particle mesh size " + fmt(p.mesh_h) +
                            " exceeds the distance from the centre to the boundary " + fmt(size) +
                            " of body " + std::to_string(i) + " (" + body_path(c, i) + ")");
  }
  // A periodic length must hold two bodies side by side for the minimum image to be unique
  // (particles/ParticleSystem.hpp).
  double r_max = 0.0;
  for (const Body& q : bodies) r_max = std::max(r_max, q.shape->bounding_radius());
  const double force_range =
      p.periodic[0] || p.periodic[1] ? particles::make_collision_model(p.collision)->range() : 0.0;
  for (int d = 0; d < 2; ++d) {
    const double len = d == 0 ? p.lx : p.ly;
    const bool pairs = bodies.size() > 1;  // a single body must only not overlap its image
    if (p.periodic[d] && !(len > (pairs ? 4.0 : 2.0) * r_max))
      throw ConfigError(
          c.file, d == 0 ? "/domain/periodic/x" : "/domain/periodic/y",
          pairs ? "a periodic length must exceed 4 x the largest bounding radius (" +
                      fmt(4.0 * r_max) + " cm) for contacts through the minimum image; " +
                      (d == 0 ? "lx = " : "ly = ") + fmt(len)
                : "the body overlaps its own periodic image: the period must "
                  "exceed its diameter " +
                      fmt(2.0 * r_max) + " cm; " + (d == 0 ? "lx = " : "ly = ") + fmt(len));
    if (pairs && p.periodic[d] && force_range > 0.0 && !(2.0 * r_max + force_range < 0.5 * len))
      throw ConfigError(c.file, "/particles/collision/range",
                        "a contact force reaching 2 x the largest bounding radius + range = " +
                            fmt(2.0 * r_max + force_range) +
                            " cm must stay below half the period (" + fmt(0.5 * len) +
                            " cm) so that it meets one image of each body");
  }
  // Sweep and prune on x: O(N log N) for scattered bodies; the overlap test is the particles'
  // own contact geometry (touching is allowed). Along a periodic direction the images one
  // period away of the bodies near the seam take part too.
  struct Image {
    std::size_t body;
    Eigen::Vector2d shift;
    double lo[2], hi[2];
  };
  std::vector<Image> images;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Body& q = bodies[i];
    for (int sx = -1; sx <= 1; ++sx)
      for (int sy = -1; sy <= 1; ++sy) {
        if ((sx != 0 && !p.periodic[0]) || (sy != 0 && !p.periodic[1])) continue;
        const Eigen::Vector2d shift(sx * p.lx, sy * p.ly);
        Image im{i,
                 shift,
                 {q.lo[0] + shift.x(), q.lo[1] + shift.y()},
                 {q.hi[0] + shift.x(), q.hi[1] + shift.y()}};
        const bool near = (sx == 0 || (im.hi[0] > 0.0 && im.lo[0] < p.lx)) &&
                          (sy == 0 || (im.hi[1] > 0.0 && im.lo[1] < p.ly));
        if (near) images.push_back(im);
      }
  }
  std::sort(images.begin(), images.end(),
            [](const Image& a, const Image& b) { return a.lo[0] < b.lo[0]; });
  for (std::size_t a = 0; a < images.size(); ++a) {
    const Image& ia = images[a];
    for (std::size_t b = a + 1; b < images.size() && images[b].lo[0] < ia.hi[0]; ++b) {
      const Image& ib = images[b];
      if (ia.body == ib.body || ia.lo[1] >= ib.hi[1] || ib.lo[1] >= ia.hi[1]) continue;
      const std::size_t i = std::min(ia.body, ib.body), j = std::max(ia.body, ib.body);
      const Image& imi = ia.body == i ? ia : ib;
      const Image& imj = ia.body == i ? ib : ia;
      const Body &bi = bodies[i], &bj = bodies[j];
      const double scale = std::min(bi.shape->bounding_radius(), bj.shape->bounding_radius());
      const particles::Pose pi{bi.pose.x + imi.shift, bi.pose.theta};
      const particles::Pose pj{bj.pose.x + imj.shift, bj.pose.theta};
      if (particles::collide(*bi.shape, pi, *bj.shape, pj).gap < -1e-12 * scale)
        throw ConfigError(
            c.file, body_path(c, j),
            "body " + std::to_string(j) + " overlaps body " + std::to_string(i) + " (" +
                body_path(c, i) + ")" +
                (imi.shift.isZero() && imj.shift.isZero() ? "" : " across a periodic side"));
    }
  }
  if (c.scene.fluid) {
    const double h = c.scene.fluid->h;
    if (p.mesh_h < h * (1.0 - 1e-12))
      throw ConfigError(c.file, "/particles/mesh_h",
                        "the particle mesh (h_p = " + fmt(p.mesh_h) +
                            ") must not be finer than the fluid mesh (h = " + fmt(h) +
                            "): Glowinski et al. (1999) and the seed (Section 3) report loss of "
                            "stability for h_p < h");
    const double range = particles::make_collision_model(p.collision)->range();
    if (range > 0.0 && range < 0.5 * h)
      c.warnings.push_back("/particles/collision: the " + p.collision.name + " force range " +
                           fmt(range) + " is below h/2 = " + fmt(0.5 * h) +
                           ": bodies may come closer than a cell before they repel "
                           "(Glowinski et al. 1999 use about h to 2h)");
    // The coupling of Eq. 30 to the viscous sub-steps (coupler/Scene.hpp).
    const auto& f = *c.scene.fluid;
    const std::vector<double> share = coupler::traction_shares(c.scene);
    for (std::size_t k = 0; k < share.size(); ++k) {
      const double ar = coupler::archimedes_number(c.scene, static_cast<int>(k));
      if (share[k] == 0.0 && ar > 0.0 && ar < coupler::kArchimedesForTraction) {
        char text[32];
        std::snprintf(text, sizeof text, "%.3g", ar);
        c.warnings.push_back(
            "/rigidity/coupling = split with body " + std::to_string(k) + " (" + body_path(c, k) +
            ") settling at Archimedes number " + text + " < " +
            fmt(coupler::kArchimedesForTraction) +
            ": its speed depends on dt rather than on its drag where the flow is creeping "
            "(docs/validation.md, viscous regime); the auto or held coupling is consistent");
        break;
      }
    }
    // Dense suspensions under the traction coupling: its uniform traction is far from a dense
    // array's, and the drag it gives is too high (docs/validation.md, settling square arrays
    // against Sangani & Acrivos 1982: +4.2 % at area fraction 0.1, +11 % at 0.2, +108 % at 0.4
    // at nu dt / h^2 = 410; +4.7 ... +13.6 % at 0.82). Area fraction of the bodies it carries.
    double carried = 0.0;
    for (std::size_t k = 0; k < share.size() && !coupler::holds_free_bodies(c.scene); ++k)
      if (share[k] >= 0.5) carried += particles::make_shape(p.bodies[k])->area();
    const double fraction = carried / (f.lx * f.ly);
    if (fraction >= 0.1) {
      char text[32];
      std::snprintf(text, sizeof text, "%.3g", fraction);
      c.warnings.push_back(
          "/rigidity/coupling: bodies with a traction share >= 1/2 fill an area fraction " +
          std::string(text) +
          " of the domain; in dense creeping suspensions the traction coupling's drag is too "
          "high (settling square arrays: +4 % at 0.1, +11 % at 0.2, 2x at 0.4; "
          "docs/validation.md, issue 12), more so where packed locally; the held coupling "
          "gives the rigid bodies' drag (-3.6 % and -9.9 % at h = 1/64, halving with h), at "
          "3 Stokes solves per free body whenever one has moved two cells");
    }
    if (c.scene.rigidity.coupling == "held")
      for (std::size_t k = 0; k < p.bodies.size(); ++k) {
        if (p.bodies[k].motion == particles::Motion::prescribed) continue;
        const double radius =
            std::sqrt(particles::make_shape(p.bodies[k])->area() / std::numbers::pi);
        if (radius < coupler::kMinHeldRadiusCells * f.h)
          throw ConfigError(c.file, body_path(c, k),
                            "the held coupling needs an equivalent radius of at least " +
                                fmt(coupler::kMinHeldRadiusCells) +
                                " h = " + fmt(coupler::kMinHeldRadiusCells * f.h) +
                                " cm (fluid nodes inside to hold); got " + fmt(radius) +
                                " cm (use rigidity.coupling = auto or traction, or a finer "
                                "fluid.h)");
      }
    if (c.scene.rigidity.coupling == "held" && f.beta > 0.0)
      throw ConfigError(c.file, "/fluid/beta",
                        "the held coupling balances the hold of the Stokes sub-step (Eq. 28) "
                        "only: beta must be 0 and alpha 1 (got beta = " +
                            fmt(f.beta) + "; remove both keys or set them)");
    if (!share.empty() && *std::max_element(share.begin(), share.end()) > 0.5 && f.beta > 0.0 &&
        c.scene.rigidity.coupling != "held")
      c.warnings.push_back("/fluid/beta = " + fmt(f.beta) +
                           " with the traction coupling: the viscous solve of Eq. 29 does not "
                           "see the pressure, so the drag still depends on dt (alpha = 1, "
                           "beta = 0 is consistent)");
  }
}

void check_output(const SceneConfig& c) {
  const auto& o = c.output;
  if (!c.scene.fluid && !o.fields.empty())
    throw ConfigError(c.file, "/output/fields", "this scene has no fluid, so no fields to write");
  const auto wants = [&](const char* f) {
    return std::find(o.fields.begin(), o.fields.end(), f) != o.fields.end();
  };
  if (c.scene.fluid) {  // a rheology's own field needs that rheology
    const auto& chosen = c.scene.fluid->rheology.name;
    const auto& registry = fluid::rheology_registry();
    for (const auto& e : registry.entries()) {
      const std::string& field = e.info.field;
      if (field.empty() || !wants(field.c_str()) || registry.at(chosen).info.field == field)
        continue;
      throw ConfigError(c.file, "/output/fields",
                        "'" + field + "' needs a rheology with a stress field (fluid.rheology \"" +
                            e.name + "\"); a " + chosen + " fluid has none");
    }
  }
  if (wants("particle_meshes") && !c.scene.particles)
    throw ConfigError(c.file, "/output/fields", "'particle_meshes' needs particles");
  if (!c.scene.fluid && !o.probes.empty())
    throw ConfigError(c.file, "/output/probes", "probes sample the fluid; this scene has no fluid");
  for (std::size_t i = 0; i < o.probes.size(); ++i) {
    const auto& pr = o.probes[i];
    const std::string path = "/output/probes/" + std::to_string(i);
    const bool name_ok =
        !pr.name.empty() && std::all_of(pr.name.begin(), pr.name.end(), [](char ch) {
          return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
        });
    if (!name_ok)
      throw ConfigError(c.file, path + "/name",
                        "must be non-empty letters, digits, '_' or '-' (it names the CSV file)");
    for (std::size_t j = 0; j < i; ++j)
      if (o.probes[j].name == pr.name)
        throw ConfigError(c.file, path + "/name", "'" + pr.name + "' is used twice");
    const auto& f = *c.scene.fluid;
    for (const auto& [pt, key] : {std::pair{pr.from, "from"}, std::pair{pr.to, "to"}})
      if ((!f.periodic[0] && (pt[0] < 0.0 || pt[0] > f.lx)) ||
          (!f.periodic[1] && (pt[1] < 0.0 || pt[1] > f.ly)))
        throw ConfigError(c.file, path + "/" + key,
                          "point (" + fmt(pt[0]) + ", " + fmt(pt[1]) + ") is outside the domain");
  }
}

/// Estimated peak memory of the run, before anything is allocated: each module's own estimate.
std::size_t estimate_bytes(const SceneConfig& c) {
  double bytes = 64.0 * 1024 * 1024;  // executable, libraries, HDF5 buffers
  if (c.scene.fluid) {
    const auto& f = *c.scene.fluid;
    bytes += static_cast<double>(fluid::estimate_memory_bytes(f));
    if (c.scene.particles) {  // output copies of the fields and u^n kept for Eq. 30
      const double nodes = (f.lx / f.h + 1.0) * (f.ly / f.h + 1.0);
      bytes += 6.0 * 8.0 * nodes;
      if (coupler::holds_free_bodies(c.scene)) {  // 3 responses per free body (Scene.hpp)
        const auto& b = c.scene.particles->bodies;
        const auto free = std::count_if(b.begin(), b.end(), [](const particles::ParticleSpec& s) {
          return s.motion != particles::Motion::prescribed;
        });
        bytes += 3.0 * static_cast<double>(free) * 8.0 * (4.0 * nodes + 0.25 * nodes);
      }
    }
  }
  if (c.scene.particles)
    bytes += static_cast<double>(particles::estimate_memory_bytes(*c.scene.particles));
  return static_cast<std::size_t>(std::min(bytes, 1e19));
}

}  // namespace

std::size_t available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::size_t kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib * 1024;
  return static_cast<std::size_t>(sysconf(_SC_PHYS_PAGES)) *
         static_cast<std::size_t>(sysconf(_SC_PAGE_SIZE));
}

void check_scene_rules(SceneConfig& c) {
  if (!c.scene.fluid && !c.scene.particles)
    throw ConfigError(c.file, "", "a scene needs a 'fluid' or a 'particles' section (or both)");
  check_time(c);
  if (c.scene.fluid) {
    check_fluid_mesh(c);
    check_viscosity_shares(c);
  }
  if (c.scene.particles) check_bodies(c);
  check_output(c);
  c.estimated_bytes = estimate_bytes(c);
  const std::size_t avail = available_memory_bytes();
  if (c.estimated_bytes > avail)
    throw ConfigError(c.file, c.scene.fluid ? "/fluid/h" : "/particles",
                      "the run needs an estimated " + gib(c.estimated_bytes) + ", more than the " +
                          gib(avail) +
                          " this machine has available; use a coarser mesh or fewer bodies");
}

}  // namespace dlm::io
