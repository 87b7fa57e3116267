#include "coupler/ScenePlan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "fluid/Rheology.hpp"
#include "fluid/VelocityBlockSolver.hpp"
#include "particles/CollisionModel.hpp"
#include "particles/CvodeIntegrator.hpp"
#include "particles/MakeShape.hpp"

namespace dlm::coupler {

namespace {
std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}
}  // namespace

double archimedes_number(const SceneOptions& o, int k) {
  const fluid::FluidOptions& f = *o.fluid;
  const particles::ParticleSpec& b = o.particles->bodies.at(static_cast<std::size_t>(k));
  const double d = 2.0 * std::sqrt(particles::make_shape(b)->area() / std::numbers::pi);
  const double g = std::hypot(f.gravity[0], f.gravity[1]);
  return std::abs(b.density - f.density) * f.density * g * d * d * d / (f.viscosity * f.viscosity);
}

bool holds_free_bodies(const SceneOptions& o) {
  const std::string& c = o.rigidity.coupling;
  if (c == "held") return true;
  if (c != "auto" || !o.fluid || !o.particles || o.fluid->beta > 0.0) return false;
  int free = 0;
  for (int k = 0; k < static_cast<int>(o.particles->bodies.size()); ++k) {
    if (o.particles->bodies[k].motion == particles::Motion::prescribed) continue;
    // Settling and creeping; a neutral body (Ar = 0) says nothing about the flow's inertia
    // (a disk carried by an inertial shear flow is as neutral as one in Stokes shear).
    const double ar = archimedes_number(o, k);
    if (!(ar > 0.0) || ar >= kArchimedesForTraction) return false;
    const double area = particles::make_shape(o.particles->bodies[k])->area();
    if (std::sqrt(area / std::numbers::pi) < kMinHeldRadiusCells * o.fluid->h) return false;
    ++free;
  }
  return free > 0 && free <= kMaxAutoHeldBodies;
}

std::vector<double> traction_shares(const SceneOptions& o) {
  const std::string& c = o.rigidity.coupling;
  if (c != "auto" && c != "traction" && c != "split" && c != "held")
    throw std::invalid_argument("unknown rigidity coupling '" + c +
                                "'; valid: auto, traction, held, split");
  std::vector<double> s;
  if (!o.fluid || !o.particles) return s;
  const bool held = holds_free_bodies(o);  // Eq. 30 then as for the traction
  for (int k = 0; k < static_cast<int>(o.particles->bodies.size()); ++k) {
    if (o.particles->bodies[k].motion == particles::Motion::prescribed) {
      s.push_back(0.0);  // no known force: the constraint sets its motion (PrescribedMotion.hpp)
    } else if (held) {
      s.push_back(1.0);
    } else if (c == "auto") {
      const double r = archimedes_number(o, k) / kArchimedesForTraction;
      const double share = 1.0 / (1.0 + r * r);
      s.push_back(share < kNegligibleTractionShare ? 0.0 : share);
    } else {
      s.push_back(c == "traction" ? 1.0 : 0.0);
    }
  }
  return s;
}

std::string describe_coupling(const SceneOptions& o) {
  const std::vector<double> s = traction_shares(o);
  if (s.empty()) return o.rigidity.coupling + " coupling";
  if (holds_free_bodies(o)) {
    std::string line = o.rigidity.coupling +
                       " coupling: held (the fluid inside each free body held rigid in Eq. 28; "
                       "3 Stokes solves per free body whenever one has moved two cells)";
    if (o.rigidity.coupling == "auto") {
      double ar = 0.0;
      for (int k = 0; k < static_cast<int>(s.size()); ++k)
        if (o.particles->bodies[k].motion != particles::Motion::prescribed)
          ar = std::max(ar, archimedes_number(o, k));
      line += ": every free body settles creeping (Archimedes number <= " + fmt(ar) + " < " +
              fmt(kArchimedesForTraction) + "), at most " + std::to_string(kMaxAutoHeldBodies) +
              " of them";
    }
    return line;
  }
  const auto [lo, hi] = std::minmax_element(s.begin(), s.end());
  std::string line = o.rigidity.coupling + " coupling, traction share " + fmt(*lo) +
                     (*hi > *lo ? " to " + fmt(*hi) : "");
  if (o.rigidity.coupling == "auto") {
    double ar_lo = archimedes_number(o, 0), ar_hi = ar_lo;
    for (int k = 1; k < static_cast<int>(s.size()); ++k) {
      ar_lo = std::min(ar_lo, archimedes_number(o, k));
      ar_hi = std::max(ar_hi, archimedes_number(o, k));
    }
    line += " (Archimedes number " + fmt(ar_lo) + (ar_hi > ar_lo ? " to " + fmt(ar_hi) : "") +
            "; 1 / (1 + (Ar / " + fmt(kArchimedesForTraction) + ")^2): 1 creeping, 0 inertial)";
  }
  return line;
}

std::vector<std::string> plan_scene(const SceneOptions& o) {
  std::vector<std::string> m;
  std::vector<std::string> left_out;
  if (o.particles) {
    m.push_back("particles: " + std::to_string(o.particles->bodies.size()) +
                " bodies, mesh h_p = " + fmt(o.particles->mesh_h));
    const auto prescribed =
        std::count_if(o.particles->bodies.begin(), o.particles->bodies.end(),
                      [](const auto& b) { return b.motion == particles::Motion::prescribed; });
    if (prescribed > 0)
      m.push_back("prescribed motion: " + std::to_string(prescribed) +
                  " bodies (fixed or driven; infinite mass in contacts, hydrodynamic load from "
                  "their constraint, coupler/PrescribedMotion.hpp)");
  } else {
    left_out.push_back("particles, collisions, rigidity step (no bodies)");
  }
  if (o.fluid) {
    const fluid::FluidOptions& f = *o.fluid;
    const long nx = std::lround(f.lx / f.h), ny = std::lround(f.ly / f.h);
    const auto& rheology = fluid::rheology_registry().at(f.rheology.name).info;
    m.push_back("fluid: " + f.rheology.name + ", advection " + f.advection + ", " +
                std::to_string(nx) + " x " + std::to_string(ny) + " cells of h = " + fmt(f.h) +
                ", pressure mesh 2h");
    m.push_back(f.time_scheme == "bdf2"
                    ? std::string("time scheme bdf2 (second order; one Stokes solve per step, "
                                  "u^{n-1} kept: 2 more values per node)")
                    : "time scheme splitting (the seed's first-order sub-steps, alpha = " +
                          fmt(f.alpha) + ", beta = " + fmt(f.beta) +
                          "; nu dt / h^2 = " + fmt(fluid::viscous_step_number(f, o.time.dt)) + ")");
    if (f.velocity_solver.name != "auto")  // the default says nothing
      m.push_back("velocity blocks: " + f.velocity_solver.name + " (" +
                  fluid::velocity_solver_registry().at(f.velocity_solver.name).description + ")");
    if (f.periodic[0] || f.periodic[1])
      m.push_back(std::string("periodic: ") +
                  (f.periodic[0] && f.periodic[1] ? "x and y"
                   : f.periodic[0]                ? "x (left = right)"
                                                  : "y (bottom = top)") +
                  "; ghost columns/rows in the multigrid, bodies through the minimum image");
    for (int a = 0; a < 2; ++a)
      if (f.periodic[a] && f.gravity[a] != 0.0)
        m.push_back(std::string("gravity along the periodic ") + (a == 0 ? "x" : "y") +
                    (o.balance_weight
                         ? ": balanced by a uniform body force on the fluid, the weight of fluid "
                           "and free bodies (no net external force; fluid.balance_weight)"
                         : ": not balanced (fluid.balance_weight = false): the box free-falls"));
    if (f.body_force[0] != 0.0 || f.body_force[1] != 0.0)
      m.push_back("body force (" + fmt(f.body_force[0]) + ", " + fmt(f.body_force[1]) +
                  ") cm/s^2 on the whole domain (a mean pressure gradient)");
    const bool polymer = !rheology.field.empty();
    m.push_back(std::string("fluid fields: velocity (2 per node), pressure (2h mesh)") +
                (polymer ? ", " + rheology.field_label + " (" +
                               std::to_string(rheology.field_components) + " per node)"
                         : ""));
    if (polymer && o.particles)
      m.push_back("polymer stress: zero inside the bodies (solid indicator per step)");
    if (!polymer)
      left_out.push_back("polymer stress and conformation field (" + f.rheology.name + ")");
  } else if (o.particles) {
    left_out.push_back("fluid, projection, rigidity step (dry particles)");
  }
  if (o.particles) {
    const auto& collision = o.particles->collision.name;
    const auto& info = particles::collision_registry().at(collision).info;
    const bool several = o.particles->bodies.size() > 1;
    m.push_back("collision: " + collision +
                (info.impulses
                     ? " (contact impulses by projected Gauss-Seidel on the contact graph)"
                 : info.has_forces ? (several ? " (cell-list neighbour search and walls)"
                                      : o.particles->periodic[0] && o.particles->periodic[1]
                                          ? " (one body, no walls: no contact to search)"
                                          : " (one body: walls only, no neighbour search)")
                                   : " (no forces)"));
    const auto& integrator = o.particles->integrator.model;
    std::string linear;  // CVODE's Newton linear solver, chosen by body count ("auto")
    if (integrator.name == "cvode" && !info.impulses)
      linear = ", linear solver " +
               particles::cvode_linear_solver(integrator.parameters,
                                              static_cast<long>(o.particles->bodies.size())) +
               " (" + std::to_string(o.particles->bodies.size()) + " bodies; dense up to " +
               std::to_string(particles::kCvodeDenseMaxBodies) + ")";
    m.push_back("integrator: " + integrator.name + linear +
                (info.impulses ? " (not used: the nonsmooth contact steps the bodies itself)"
                 : o.fluid     ? ""
                               : " (dry: gravity applied by the integrator)"));
    if (o.fluid) m.push_back("rigidity: " + o.rigidity.solver + ", " + describe_coupling(o));
    if (o.fluid && o.rigidity.virtual_mass > 0.0) {
      long light = 0;
      for (const auto& b : o.particles->bodies) light += b.density < o.fluid->density;
      if (light > 0) {
        std::ostringstream line;
        line << "rigidity: virtual mass " << o.rigidity.virtual_mass
             << " rho_f V on both sides of Eq. 30 for the " << light
             << (light == 1 ? " body" : " bodies")
             << " lighter than the fluid (Schwarz et al. 2015; coupler/Scene.hpp)";
        m.push_back(line.str());
      }
    }
  }
  for (const auto& l : left_out) m.push_back("not built: " + l);
  return m;
}

}  // namespace dlm::coupler
