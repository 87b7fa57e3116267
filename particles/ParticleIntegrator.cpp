#include "particles/ParticleIntegrator.hpp"

#include "particles/ContactSearch.hpp"
#include "particles/CvodeIntegrator.hpp"
#include "particles/NonsmoothContact.hpp"
#include "particles/ParticleFailure.hpp"
#include "particles/SubstepIntegrator.hpp"

#include <algorithm>
#include <cmath>

#include <sstream>
#include <stdexcept>

namespace dlm::particles {

StepResult ParticleIntegrator::step(const ParticleSystem& system, CollisionForces& forces,
                                    const StepInput& in) {
  const int n = system.n_bodies();
  if (!(in.dt > 0.0) || !std::isfinite(in.dt)) {
    throw std::invalid_argument("ParticleIntegrator::step: dt must be finite and > 0");
  }
  if (in.x.cols() != n || in.theta.size() != n || in.u.cols() != n || in.u_prev.cols() != n ||
      in.omega.size() != n || in.omega_prev.size() != n) {
    throw std::invalid_argument("ParticleIntegrator::step: state arrays must have N columns");
  }
  StepResult out;
  forces.reset_diagnostics();
  const NonsmoothContact* impulses = forces.model().nonsmooth();
  if (impulses)
    advance_by_impulses(system, *impulses, in, out);
  else
    advance(system, forces, in, out);
  if (system.any_prescribed())
    for (int i = 0; i < n; ++i) {
      if (!system.prescribed(i)) continue;  // moves at its (U, omega) = in.u, in.omega
      out.x.col(i) = in.x.col(i) + in.dt * in.u.col(i);
      out.theta[i] = in.theta[i] + in.dt * in.omega[i];
      out.collision_acceleration.col(i).setZero();
      out.collision_angular_acceleration[i] = 0.0;
      out.collision_velocity_change.col(i).setZero();
      out.collision_angular_velocity_change[i] = 0.0;
    }

  const double t1 = in.time + in.dt;
  const long step1 = in.step + 1;
  std::vector<int> bad;
  for (int i = 0; i < n; ++i) {
    if (!out.x.col(i).allFinite() || !std::isfinite(out.theta[i]) ||
        !out.collision_acceleration.col(i).allFinite() ||
        !std::isfinite(out.collision_angular_acceleration[i])) {
      bad.push_back(i);
    }
  }
  if (!bad.empty()) {
    throw ParticleFailure(bad, t1, step1,
                          "non-finite position or collision acceleration (" + name() +
                              " integrator); the collision is too stiff for dt: reduce dt, "
                              "raise integrator.substeps or use integrator.model = \"cvode\"");
  }
  // A periodic direction has no bound: centres there are unwrapped (PeriodicBox.hpp).
  const bool px = system.periodic(0), py = system.periodic(1);
  for (int i = 0; i < n; ++i) {
    const double x = out.x(0, i), y = out.x(1, i);
    if ((!px && (x < 0.0 || x > system.lx())) || (!py && (y < 0.0 || y > system.ly())))
      bad.push_back(i);
  }
  if (!bad.empty()) {
    std::ostringstream msg;
    msg << "centre left the box [0, " << system.lx() << "] x [0, " << system.ly() << "] (at ("
        << out.x(0, bad[0]) << ", " << out.x(1, bad[0]) << ")); " << name() << " integrator";
    throw ParticleFailure(bad, t1, step1, msg.str());
  }
  // Contacts at X^{n+1}, merged with those seen during the step (substep: real sub-states).
  ContactDiagnostics during = forces.diagnostics();
  if (system.n_bodies() > 0 && forces.model().has_forces()) {
    Eigen::Matrix2Xd f;
    Eigen::VectorXd tq;
    const Eigen::Matrix2Xd u0 = 0.5 * (in.u + in.u_prev);
    const Eigen::VectorXd w0 = 0.5 * (in.omega + in.omega_prev);
    forces.reset_diagnostics();
    forces.compute(out.x, out.theta, u0, w0, f, tq);
    out.contacts = forces.diagnostics();
    if (during.min_relative_gap < out.contacts.min_relative_gap) {
      during.n_contacts = out.contacts.n_contacts;
      out.contacts = during;
    }
  }
  if (impulses && n > 0) out.contacts = contact_diagnostics(system, out.x, out.theta);
  if (out.contacts.min_relative_gap < -options_.max_penetration) {
    std::vector<int> who{out.contacts.body_i};
    std::string other = "a wall";
    if (out.contacts.body_j >= 0) {
      who.push_back(out.contacts.body_j);
      other = "each other";
    }
    std::ostringstream msg;
    msg << "penetration of " << -out.contacts.min_gap << " cm into " << other << " (more than "
        << options_.max_penetration << " x the bounding radius): ";
    if (impulses)
      msg << "the nonsmooth contact did not keep them apart (bodies started overlapping, or the "
             "Gauss-Seidel sweeps did not converge: raise collision.max_sweeps)";
    else
      msg << "the " << name()
          << " integrator is unstable for this contact stiffness; reduce dt, raise "
             "integrator.substeps, soften the contact or use integrator.model = \"cvode\"";
    throw ParticleFailure(who, t1, step1, msg.str());
  }
  return out;
}

void ParticleIntegrator::advance_by_impulses(const ParticleSystem& system,
                                             const NonsmoothContact& model, const StepInput& in,
                                             StepResult& out) {
  // NonsmoothContact.hpp: the free mean velocity of the step from U^n (not the seed's
  // (U^n + U^{n-1}) / 2: after an impulse U^{n-1} is the velocity before it, which the average
  // would bring back and make the body bounce), the impulses, X^{n+1} = X^n + dt V+.
  const double dt = in.dt;
  const Eigen::Matrix2Xd v_free =
      in.u + 0.5 * dt * in.external_acceleration * system.mobility().transpose();
  const Eigen::VectorXd w_free = in.omega;
  const ImpulseSolve s = model.solve(system, in.x, in.theta, v_free, w_free, dt);
  out.x = in.x + dt * s.v;
  out.theta = in.theta + dt * s.w;
  out.collision_velocity_change = s.v - v_free;
  out.collision_angular_velocity_change = s.w - w_free;
  out.collision_acceleration = out.collision_velocity_change / dt;
  out.collision_angular_acceleration = out.collision_angular_velocity_change / dt;
  out.contact_sweeps = s.sweeps;
  out.contacts_converged = s.converged;
}

ContactDiagnostics contact_diagnostics(const ParticleSystem& system, const Eigen::Matrix2Xd& x,
                                       const Eigen::VectorXd& theta) {
  ContactDiagnostics d;
  const Eigen::VectorXd& radius = system.bounding_radii();
  for_each_contact(system, x, theta, 0.0, [&](int i, int j, const Contact& c, const auto&) {
    ++d.n_contacts;
    const double r_min = j >= 0 ? std::min(radius[i], radius[j]) : radius[i];
    if (c.gap / r_min < d.min_relative_gap) {
      d.min_relative_gap = c.gap / r_min;
      d.min_gap = c.gap;
      d.body_i = i;
      d.body_j = j;
    }
  });
  return d;
}

const IntegratorRegistry& integrator_registry() {
  static const IntegratorRegistry registry("integrator", "particles.integrator.model",
                                           {substep_integrator_entry(), cvode_integrator_entry()});
  return registry;
}

std::unique_ptr<ParticleIntegrator> make_particle_integrator(const IntegratorOptions& options) {
  return integrator_registry().make(options.model, options);
}

}  // namespace dlm::particles
