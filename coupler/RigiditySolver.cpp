#include "coupler/RigiditySolver.hpp"

#include <cmath>
#include <stdexcept>

#include "coupler/DirectRigiditySolver.hpp"
#include "coupler/UzawaCgRigiditySolver.hpp"

namespace dlm::coupler {

Eigen::Vector3d rigid_part(const Eigen::VectorXd& u_nodes, const Eigen::SparseMatrix<double>& w,
                           const Eigen::MatrixXd& r) {
  const Eigen::Index n = w.rows();
  // W2 = blockdiag(W, W); xi = (R^T W2 R)^{-1} R^T W2 u   (Eq. 24a, 24b)
  Eigen::MatrixXd w2r(2 * n, 3);
  w2r.topRows(n) = w * r.topRows(n);
  w2r.bottomRows(n) = w * r.bottomRows(n);
  const Eigen::Matrix3d m = r.transpose() * w2r;
  return m.ldlt().solve(w2r.transpose() * u_nodes);
}

Eigen::MatrixXd RigidityProblem::cluster_rigid_modes() const {
  const Eigen::Index np = n_particle_nodes();
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(2 * np, 3 * static_cast<Eigen::Index>(bodies.size()));
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const auto& body = bodies[k];
    const Eigen::Index c = 3 * static_cast<Eigen::Index>(k);
    r.block(body.offset, c, body.n_nodes, 3) = body.r.topRows(body.n_nodes);
    r.block(np + body.offset, c, body.n_nodes, 3) = body.r.bottomRows(body.n_nodes);
  }
  return r;
}

RigidityResult RigiditySolver::solve(const RigidityProblem& p) const {
  const Eigen::Index nl = p.n_local();
  if (p.b.size() != 2 * nl || p.u_fixed.size() != 2 * nl ||
      static_cast<Eigen::Index>(p.fixed.size()) != nl || p.pi.cols() != nl)
    throw std::invalid_argument("RigiditySolver: inconsistent problem sizes");
  RigidityResult res;
  solve_cluster(p, res);
  measure(p, res.u, &res);
  return res;
}

double RigiditySolver::measure(const RigidityProblem& p, const Eigen::VectorXd& u,
                               RigidityResult* out) {
  const Eigen::Index nl = p.n_local();
  // Measure rigidity: ||D[Pi u]||_{L2(P)}^2 = (Pi u)^T K (Pi u) per body. Pi u once for the
  // cluster (per body it cost n_b products over the whole cluster: most of a 700-body bed's
  // step in sedimentation_1000).
  const bool with_start = p.u_start.size() == 2 * nl;
  const Eigen::VectorXd pux = p.pi * u.head(nl), puy = p.pi * u.tail(nl);
  Eigen::VectorXd psx, psy;
  if (with_start) psx = p.pi * p.u_start.head(nl), psy = p.pi * p.u_start.tail(nl);
  auto body_nodes = [](const Eigen::VectorXd& vx, const Eigen::VectorXd& vy,
                       const RigidityProblem::Body& body) {
    Eigen::VectorXd up(2 * body.n_nodes);
    up << vx.segment(body.offset, body.n_nodes), vy.segment(body.offset, body.n_nodes);
    return up;
  };
  // ||D[u]|| of the deviation from the fitted rigid motion (D[R xi] = 0 exactly), so that the
  // quadratic form does not lose half the digits to round-off.
  auto strain_of = [&](const Eigen::VectorXd& up, const RigidityProblem::Body& body,
                       Eigen::Vector3d& rigid) {
    rigid = rigid_part(up, body.w, body.r);
    const Eigen::VectorXd dev = up - body.r * rigid;
    return std::sqrt(std::max(0.0, dev.dot(body.k * dev)) / body.area);
  };
  double residual = 0.0, rms = 0.0;
  if (out) out->rigid.clear();
  for (const auto& body : p.bodies) {
    Eigen::Vector3d rigid;
    const double strain = strain_of(body_nodes(pux, puy, body), body, rigid);
    // Relative to the strain the step started from plus the body's own rate (|U| + |omega| R)/R,
    // R = sqrt(|P| / pi): dimensionless, and defined when the fluid starts at rest.
    double start_strain = 0.0;
    if (with_start) {
      Eigen::Vector3d unused;
      start_strain = strain_of(body_nodes(psx, psy, body), body, unused);
    }
    const double radius = std::sqrt(body.area / 3.141592653589793);
    const double scale =
        start_strain + (rigid.head<2>().norm() + std::abs(rigid[2]) * radius) / radius;
    const double relative = scale > 0.0 ? strain / scale : strain;
    rms = std::max(rms, strain);
    residual = std::max(residual, relative);
    if (out) out->rigid.push_back(rigid);
  }
  if (out) {
    out->rms_strain_rate = rms;
    out->residual = residual;
  }
  return residual;
}

const RigiditySolverRegistry& rigidity_solver_registry() {
  static const RigiditySolverRegistry registry(
      "rigidity solver", "rigidity.solver",
      {uzawa_cg_rigidity_solver_entry(), direct_rigidity_solver_entry()});
  return registry;
}

const std::vector<CouplingInfo>& rigidity_couplings() {
  static const std::vector<CouplingInfo> list = {
      {"auto",
       "held where every free body settles creeping (Archimedes number 0 < Ar < 200) and there "
       "are at most 8 of them; else per body a share 1 / (1 + (Ar / 200)^2) of traction: traction "
       "for creeping settling, split for inertial (coupler/Scene.hpp)"},
      {"traction",
       "the forces on the bodies' excess mass enter Eqs. 28-29 as a boundary traction "
       "(drag independent of dt in the viscous limit, with fluid.alpha = 1; 2 % slow between "
       "walls at k = 0.2: the uniform traction, docs/validation.md)"},
      {"held",
       "the fluid inside each free body is held rigid in Eq. 28 at a velocity solved so that "
       "the hold's force is the known force on the excess mass (drag of the rigid body, "
       "independent of dt, first order in h; 3 extra Stokes solves per free body whenever one "
       "has moved two cells; fluid.beta = 0)"},
      {"split", "the seed's Eqs. 28-30 as written (in creeping flow speeds depend on dt)"}};
  return list;
}

const std::vector<CouplingInfo>& rigidity_excess_inertia_forms() {
  static const std::vector<CouplingInfo> list = {
      {"field",
       "the seed's Eq. 30: (rho_s - rho_f) ((u^{n+1} - u^n) / dt + (u^{n+2/3} . grad) u^{n+2/3}) "
       "with the fluid's u^n on the moved particle mesh"},
      {"rigid",
       "the body's own motion: its rigid velocity U^n + omega^n x r in place of u^n and its "
       "centripetal acceleration for the convective term (conserves momentum to round-off)"}};
  return list;
}

std::unique_ptr<RigiditySolver> make_rigidity_solver(const RigidityOptions& options) {
  return rigidity_solver_registry().make(options.solver, {}, options);
}

}  // namespace dlm::coupler
