#include "coupler/RigidityAssembly.hpp"

#include <numeric>
#include <unordered_map>

#include "coupler/ParticleMeshOperators.hpp"

namespace dlm::coupler {

RigidityProblem assemble_rigidity_problem(const std::vector<RigidBodyInput>& bodies,
                                          const std::vector<int>& members, const RigidFluidInput& f,
                                          Projection& projection) {
  std::vector<NodeLocation> all;
  for (int k : members)
    all.insert(all.end(), bodies[k].locations.begin(), bodies[k].locations.end());
  projection = Projection(all);
  const auto& global = projection.global();
  const Eigen::Index nl = projection.n_local();

  RigidityProblem p;
  p.pi = projection.matrix();
  p.d.resize(nl);
  p.fixed.resize(nl);
  p.u_fixed = Eigen::VectorXd::Zero(2 * nl);
  p.u_start.resize(2 * nl);
  Eigen::VectorXd u_star(2 * nl), u_old(2 * nl);
  for (Eigen::Index i = 0; i < nl; ++i) {
    const int g = global[i];
    p.d[i] = f.inertia * f.density * (*f.lumped_mass)[g] / f.dt;  // D = inertia rho_f m_i / dt
    p.fixed[i] = (*f.fixed)[g];
    u_star[i] = (*f.u_star)[g];
    u_star[nl + i] = (*f.v_star)[g];
    u_old[i] = (*f.u_old)[g];
    u_old[nl + i] = (*f.v_old)[g];
    if (p.fixed[i]) {
      p.u_fixed[i] = u_star[i];
      p.u_fixed[nl + i] = u_star[nl + i];
    }
  }
  p.u_start = u_star;
  p.b.resize(2 * nl);
  p.b.head(nl) = p.d.cwiseProduct(u_star.head(nl));
  p.b.tail(nl) = p.d.cwiseProduct(u_star.tail(nl));

  const Eigen::Index np = p.pi.rows();
  const Eigen::VectorXd pu_old_x = p.pi * u_old.head(nl), pu_old_y = p.pi * u_old.tail(nl);
  Eigen::VectorXd load(2 * np);  // the bracket of b, at the particle nodes, before W
  Eigen::Index offset = 0;
  for (int k : members) {
    const auto& bi = bodies[k];
    RigidityProblem::Body b;
    b.offset = offset;
    b.n_nodes = bi.nodes.cols();
    b.w = particle_mass_matrix(bi.nodes, *bi.triangles);
    b.k = deformation_matrix(bi.nodes, *bi.triangles);
    b.r = rigid_modes(bi.nodes, bi.centre);
    b.area = Eigen::VectorXd::Ones(b.n_nodes).dot(b.w * Eigen::VectorXd::Ones(b.n_nodes));
    const double drho = bi.density - f.density;
    b.delta_rho_over_dt = (drho + bi.virtual_density) / f.dt;
    const double vm = bi.virtual_density / f.dt;
    const Eigen::Vector3d& dxi = bi.previous_change;
    const Eigen::Index n = b.n_nodes;
    for (Eigen::Index i = 0; i < n; ++i) {
      // A_c + alpha_c x r (Eq. 27, rigid collision acceleration field)
      const double rx = bi.nodes(0, i) - bi.centre.x(), ry = bi.nodes(1, i) - bi.centre.y();
      const double acx = bi.collision_acc.x() - bi.collision_ang_acc * ry;
      const double acy = bi.collision_acc.y() + bi.collision_ang_acc * rx;
      double cx = bi.convective.size() ? bi.convective[i] : 0.0;
      double cy = bi.convective.size() ? bi.convective[n + i] : 0.0;
      double ox = pu_old_x[offset + i], oy = pu_old_y[offset + i];
      if (bi.rigid_inertia) {  // the body's own motion (SceneOptions.hpp, excess_inertia)
        const Eigen::Vector3d& m = bi.motion_n;
        ox = m[0] - m[2] * ry;
        oy = m[1] + m[2] * rx;
        cx = -m[2] * m[2] * rx;  // omega x (omega x r)
        cy = -m[2] * m[2] * ry;
      }
      // Virtual mass: its part of E Pi u^n above, plus the last step's change (U^n - U^{n-1}).
      const double vx = vm * (dxi[0] - dxi[2] * ry), vy = vm * (dxi[1] + dxi[2] * rx);
      load[offset + i] =
          b.delta_rho_over_dt * ox - drho * (cx - f.gravity.x()) + bi.density * acx + vx;
      load[np + offset + i] =
          b.delta_rho_over_dt * oy - drho * (cy - f.gravity.y()) + bi.density * acy + vy;
    }
    // Apply W per body, in place; less what the viscous sub-steps applied.
    Eigen::VectorXd lx = b.w * load.segment(offset, n), ly = b.w * load.segment(np + offset, n);
    if (bi.applied_force.size()) {
      lx -= bi.applied_force.head(n);
      ly -= bi.applied_force.tail(n);
    }
    load.segment(offset, n) = lx;
    load.segment(np + offset, n) = ly;
    p.bodies.push_back(std::move(b));
    offset += n;
  }
  p.b.head(nl) += p.pi.transpose() * load.head(np);
  p.b.tail(nl) += p.pi.transpose() * load.tail(np);
  return p;
}

void scatter_rigidity_result(const Projection& projection, const RigidityResult& result,
                             Eigen::VectorXd& u, Eigen::VectorXd& v) {
  const auto& global = projection.global();
  const Eigen::Index nl = projection.n_local();
  for (Eigen::Index i = 0; i < nl; ++i) {
    u[global[i]] = result.u[i];
    v[global[i]] = result.u[nl + i];
  }
}

std::vector<std::vector<int>> rigidity_clusters(const std::vector<RigidBodyInput>& bodies) {
  std::vector<int> all(bodies.size());
  std::iota(all.begin(), all.end(), 0);
  return rigidity_clusters(bodies, all);
}

std::vector<std::vector<int>> rigidity_clusters(const std::vector<RigidBodyInput>& bodies,
                                                const std::vector<int>& members) {
  const int n = static_cast<int>(members.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::unordered_map<int, int> owner;  // fluid node -> first member touching it
  for (int k = 0; k < n; ++k)
    for (const auto& l : bodies[members[k]].locations)
      for (int node : l.nodes) {
        const auto [it, inserted] = owner.emplace(node, k);
        if (!inserted) parent[find(k)] = find(it->second);
      }
  std::vector<std::vector<int>> clusters;
  std::unordered_map<int, int> index;
  for (int k = 0; k < n; ++k) {
    const int root = find(k);
    const auto [it, inserted] = index.emplace(root, static_cast<int>(clusters.size()));
    if (inserted) clusters.emplace_back();
    clusters[it->second].push_back(members[k]);
  }
  return clusters;
}

}  // namespace dlm::coupler
