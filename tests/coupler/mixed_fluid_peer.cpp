// A stand-in CFD solver for the LAMMPS-side coupling tests: a well-mixed fluid (one velocity U for
// the whole box) that speaks the full coupling protocol. CFD rank r of n owns the slab r of the
// DEM box along x. Each step the fluid takes the particles' averaged forces back:
// rho_f V_f dU = -sum(F_avg) N dt (two-way), so the momentum of fluid + particles is conserved to
// round-off; alpha_f = 1 - sum(V_p) / V_box. Options:
//   --U ux uy uz     initial fluid velocity (default 0)
//   --log FILE       rank 0 appends "step U_x U_y U_z alpha" after each exchange
//   --crash-after K  exit abruptly (status 3) at the K-th fluid step
//   --refuse TEXT    refuse the setup with this reason
//   --shrink F       report sub-domains F times as tall in y (particles can fall outside)
//   --protocol N     speak protocol version N in the handshake
// Other arguments (-case DIR, -parallel) are accepted and ignored, as lesDemFoam takes them.
#include "jkrflow/coupler/session.h"
#include "peer_main.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace cpl = jkrflow::coupler;

int main(int argc, char **argv)
{
  double U[3] = {0, 0, 0}, shrink = 1.0;
  long crash_after = -1;
  std::string log, refuse;
  for (int i = 1; i < argc; i++) {   // --protocol is peer_main's
    const std::string a = argv[i];
    if (a == "--U" && i + 3 < argc) {
      for (int d = 0; d < 3; d++) U[d] = std::atof(argv[++i]);
    } else if (a == "--log" && i + 1 < argc) {
      log = argv[++i];
    } else if (a == "--crash-after" && i + 1 < argc) {
      crash_after = std::atol(argv[++i]);
    } else if (a == "--refuse" && i + 1 < argc) {
      refuse = argv[++i];
    } else if (a == "--shrink" && i + 1 < argc) {
      shrink = std::atof(argv[++i]);
    }
  }
  // A solver that fails exits with status 1, as lesDemFoam does.
  return cpl::test::peer_main(argc, argv, {"mixed_fluid_peer", 60.0, 1}, [&](const cpl::test::Peer &peer) {
    const int rank = peer.rank, size = peer.size;
    cpl::CfdSession session(peer.inter, MPI_COMM_WORLD, 60.0);
    const cpl::Setup s = session.receive_setup();
    cpl::Box mine;
    const double L = s.hi[0] - s.lo[0];
    for (int d = 0; d < 3; d++) {
      mine.lo[d] = s.lo[d];
      mine.hi[d] = s.hi[d];
    }
    mine.lo[0] = s.lo[0] + L * rank / size;
    mine.hi[0] = s.lo[0] + L * (rank + 1) / size;
    const double ymid = 0.5 * (s.lo[1] + s.hi[1]), hy = 0.5 * (s.hi[1] - s.lo[1]) * shrink;
    mine.lo[1] = ymid - hy;
    mine.hi[1] = ymid + hy;
    session.send_domain(refuse, s.rho_f, s.mu_f, mine);
    if (!refuse.empty()) throw cpl::CouplingError("refused: " + refuse);
    const double Vbox = (s.hi[0] - s.lo[0]) * (s.hi[1] - s.lo[1]) * (s.hi[2] - s.lo[2]);
    const double dt_cfd = s.steps_per_exchange * s.dt_dem;
    long nstep = 0;
    std::int64_t step = 0;
    for (;;) {
      const cpl::Command cmd = session.next(step);
      if (cmd == cpl::Command::stop || cmd == cpl::Command::write) {   // nothing to write: acknowledge
        session.send_ack(nstep * dt_cfd, step);
        if (cmd == cpl::Command::stop) break;
        continue;
      }
      const std::vector<double> &p = session.receive_particles();
      const int n = int(p.size()) / cpl::particle_width;
      std::vector<char> own(n);
      double local[4] = {0, 0, 0, 0}, total[4];   // sum of particle volume, of forces
      for (int k = 0; k < n; k++) {
        const double *r = &p[std::size_t(k) * cpl::particle_width];
        const double x = r[cpl::p_x], y = r[cpl::p_y];
        own[k] = x >= mine.lo[0] && (x < mine.hi[0] || rank == size - 1) && y >= mine.lo[1] && y <= mine.hi[1];
        if (!own[k]) continue;
        const double rad = r[cpl::p_radius];
        local[0] += 4.0 / 3.0 * M_PI * rad * rad * rad;
        for (int d = 0; d < 3; d++) local[1 + d] += r[cpl::p_fx + d];
      }
      MPI_Allreduce(local, total, 4, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
      const double Vf = Vbox - total[0], alpha = Vf / Vbox;
      if (cmd == cpl::Command::step) {
        if (++nstep == crash_after) std::_Exit(3);
        if (s.two_way)
          for (int d = 0; d < 3; d++) U[d] -= total[1 + d] * dt_cfd / (s.rho_f * Vf);
      }
      // One velocity and one alpha for the whole box, no vorticity; the fields by name (layout.h).
      std::vector<double> out(std::size_t(n) * cpl::sample_width, 0.0);
      for (int k = 0; k < n; k++) {
        double *o = &out[std::size_t(k) * cpl::sample_width];
        o[cpl::s_found] = own[k] ? 1.0 : 0.0;
        for (int d = 0; d < 3; d++) o[cpl::s_ux + d] = U[d];
        o[cpl::s_alpha] = alpha;
      }
      session.send_samples(out);
      if (rank == 0 && !log.empty()) {
        if (FILE *f = std::fopen(log.c_str(), "a")) {
          std::fprintf(f, "%lld %.17g %.17g %.17g %.17g\n", (long long) step, U[0], U[1], U[2], alpha);
          std::fclose(f);
        }
      }
    }
  });
}
