#include "jkrflow/coupler/session.h"

#include "jkrflow/coupler/exchange.h"
#include "jkrflow/coupler/intercomm.h"

#include <algorithm>
#include <cstring>

namespace jkrflow {
namespace coupler {

namespace {

// Root-to-root message with a timed, sleeping wait.
void send_root(const void *buf, int n, MPI_Datatype type, int tag, MPI_Comm inter, double timeout, const char *what)
{
  MPI_Request r;
  MPI_Isend(const_cast<void *>(buf), n, type, 0, tag, inter, &r);
  if (!wait_for(r, timeout)) {
    if (!peer_failure().empty()) throw CouplingError(std::string("while sending ") + what + ", " + peer_failure());
    throw CouplingError(std::string("the peer did not take ") + what + " within " + format_seconds(timeout) + " s (" +
                        silence_reason() + ")");
  }
}
void recv_root(void *buf, int n, MPI_Datatype type, int tag, MPI_Comm inter, double timeout, const char *what)
{
  MPI_Request r;
  MPI_Irecv(buf, n, type, 0, tag, inter, &r);
  if (!wait_for(r, timeout)) {
    if (!peer_failure().empty()) throw CouplingError(std::string("while waiting for ") + what + ", " + peer_failure());
    throw CouplingError(std::string("no ") + what + " from the peer within " + format_seconds(timeout) + " s (" +
                        silence_reason() + ")");
  }
}
// Broadcast within one side, waiting without spinning (the root may be waiting on the peer).
void bcast(void *buf, int n, MPI_Datatype type, MPI_Comm local, double timeout, const char *what)
{
  MPI_Request r;
  MPI_Ibcast(buf, n, type, 0, local, &r);
  if (!wait_for(r, timeout, MPI_STATUS_IGNORE, false))
    throw CouplingError(std::string("waiting for ") + what + " timed out");
}
void bcast_string(std::string &s, MPI_Comm local, double timeout)
{
  int n = int(s.size());
  bcast(&n, 1, MPI_INT, local, timeout, "a message");
  s.resize(n);
  if (n) bcast(&s[0], n, MPI_CHAR, local, timeout, "a message");
}

struct CommandMsg {
  std::int32_t cmd;
  std::int32_t flags;   // bit 0: write the fields after this step
  std::int64_t step;
};

}  // namespace

// --- DEM side

DemSession::DemSession(MPI_Comm i, MPI_Comm l, double timeout_s) : inter(i), local(l), timeout(timeout_s), me(0)
{
  MPI_Comm_rank(local, &me);
}

const Domain &DemSession::setup(const Setup &s)
{
  config = s;
  if (me == 0) send_root(&s, sizeof(Setup), MPI_BYTE, tag_setup, inter, timeout, "the setup");
  // Domain: error length, error, rho, mu, number of boxes, boxes
  std::vector<double> head(3, 0.0);
  std::string error;
  int ncfd = 0;
  if (me == 0) {
    int len = 0;
    recv_root(&len, 1, MPI_INT, tag_domain, inter, timeout, "answer to the setup");
    error.resize(len);
    if (len) recv_root(&error[0], len, MPI_CHAR, tag_domain, inter, timeout, "answer to the setup");
    recv_root(head.data(), 3, MPI_DOUBLE, tag_domain, inter, timeout, "answer to the setup");
  }
  bcast_string(error, local, timeout);
  bcast(head.data(), 3, MPI_DOUBLE, local, timeout, "the CFD domain");
  ncfd = int(head[2]);
  std::vector<double> boxes(6 * ncfd);
  if (me == 0 && ncfd)
    recv_root(boxes.data(), 6 * ncfd, MPI_DOUBLE, tag_domain, inter, timeout, "the CFD sub-domains");
  if (ncfd) bcast(boxes.data(), 6 * ncfd, MPI_DOUBLE, local, timeout, "the CFD sub-domains");
  if (!error.empty()) throw CouplingError("the CFD solver refused the setup: " + error);
  domain.error = error;
  domain.rho_f = head[0];
  domain.mu_f = head[1];
  domain.boxes.assign(ncfd, Box());
  for (int r = 0; r < ncfd; r++)
    for (int d = 0; d < 3; d++) {
      domain.boxes[r].lo[d] = boxes[6 * r + d];
      domain.boxes[r].hi[d] = boxes[6 * r + 3 + d];
    }
  Periodicity per;
  for (int d = 0; d < 3; d++) {
    per.periodic[d] = s.periodic[d] != 0;
    per.length[d] = s.hi[d] - s.lo[d];
  }
  router = Router(domain.boxes, per, s.margin);
  return domain;
}

void DemSession::command(Command cmd, std::int64_t step, std::int32_t flags)
{
  if (me != 0) return;
  const CommandMsg m = {static_cast<std::int32_t>(cmd), flags, step};
  send_root(&m, sizeof(m), MPI_BYTE, tag_command, inter, timeout, "a command");
}

void DemSession::exchange(Command cmd, std::int64_t step, const double *records, int n, std::vector<double> &samples,
                          bool write_after)
{
  double t0 = MPI_Wtime();
  command(cmd, step, write_after ? 1 : 0);
  plan.build(router, records + p_x, n, particle_width);
  const int ncfd = router.ncfd();
  std::vector<double> send(std::size_t(plan.total()) * particle_width);
  for (int k = 0; k < plan.total(); k++) {
    double *out = &send[std::size_t(k) * particle_width];
    std::memcpy(out, records + std::size_t(plan.index[k]) * particle_width, sizeof(double) * particle_width);
    for (int d = 0; d < 3; d++) out[p_x + d] += plan.shift[k][d];
  }
  std::vector<int> counts(ncfd), none(ncfd, 0), rc, ac;
  for (int r = 0; r < ncfd; r++) counts[r] = plan.counts[r] * particle_width;
  std::vector<double> empty, recv, answers;
  const double waited0 = exchange_wait_seconds();
  double t1 = MPI_Wtime();
  times.pack += t1 - t0;
  coupler::exchange(inter, send, counts, recv, rc, timeout, "sending the particles to the CFD solver");
  coupler::exchange(inter, empty, none, answers, ac, timeout, "waiting for the CFD solver's fluid samples");
  double t2 = MPI_Wtime();
  times.wait += exchange_wait_seconds() - waited0;
  times.pack += (t2 - t1) - (exchange_wait_seconds() - waited0);
  if (answers.size() != std::size_t(plan.total()) * sample_width)
    throw CouplingError("the CFD solver returned " + std::to_string(answers.size() / sample_width) + " samples for " +
                        std::to_string(plan.total()) + " particles");
  samples.assign(std::size_t(n) * sample_width, 0.0);
  for (int k = 0; k < plan.total(); k++) {
    const double *a = &answers[std::size_t(k) * sample_width];
    double *s = &samples[std::size_t(plan.index[k]) * sample_width];
    if (a[s_found] != 0.0 && s[s_found] == 0.0) std::memcpy(s, a, sizeof(double) * sample_width);
  }
  times.unpack += MPI_Wtime() - t2;
  times.exchanges++;
}

Ack DemSession::write(std::int64_t step)
{
  Ack a;
  command(Command::write, step);
  if (me == 0) recv_root(&a, sizeof(a), MPI_BYTE, tag_ack, inter, timeout, "the CFD side's written fields");
  bcast(&a, sizeof(a), MPI_BYTE, local, timeout, "the CFD write");
  return a;
}

void DemSession::stop(std::int64_t step)
{
  if (stopped) return;
  stopped = true;
  command(Command::stop, step);
  // The solver writes its last fields before it answers: a large case may take a while, and
  // disconnecting earlier would end it mid-write.
  Ack a;
  if (me == 0) recv_root(&a, sizeof(a), MPI_BYTE, tag_ack, inter, timeout, "the CFD side's last write");
  bcast(&a, sizeof(a), MPI_BYTE, local, timeout, "the CFD side's last write");
}

// --- CFD side

CfdSession::CfdSession(MPI_Comm i, MPI_Comm l, double timeout_s) : inter(i), local(l), timeout(timeout_s), me(0)
{
  MPI_Comm_rank(local, &me);
}

Setup CfdSession::receive_setup()
{
  Setup s;
  if (me == 0) recv_root(&s, sizeof(Setup), MPI_BYTE, tag_setup, inter, timeout, "setup");
  bcast(&s, sizeof(Setup), MPI_BYTE, local, timeout, "the setup");
  timeout = std::max(timeout, s.idle_timeout_s);
  return s;
}

void CfdSession::send_domain(const std::string &error, double rho_f, double mu_f, const Box &mine)
{
  int nlocal = 1;
  MPI_Comm_size(local, &nlocal);
  const double b[6] = {mine.lo[0], mine.lo[1], mine.lo[2], mine.hi[0], mine.hi[1], mine.hi[2]};
  std::vector<double> all(6 * nlocal);
  MPI_Gather(b, 6, MPI_DOUBLE, all.data(), 6, MPI_DOUBLE, 0, local);
  if (me == 0) {
    const int len = int(error.size());
    send_root(&len, 1, MPI_INT, tag_domain, inter, timeout, "the answer to the setup");
    if (len) send_root(error.data(), len, MPI_CHAR, tag_domain, inter, timeout, "the answer to the setup");
    const double head[3] = {rho_f, mu_f, double(nlocal)};
    send_root(head, 3, MPI_DOUBLE, tag_domain, inter, timeout, "the answer to the setup");
    send_root(all.data(), 6 * nlocal, MPI_DOUBLE, tag_domain, inter, timeout, "the sub-domains");
  }
}

Command CfdSession::next(std::int64_t &step)
{
  CommandMsg m = {0, 0, 0};
  const double t0 = MPI_Wtime();   // the CFD side's idle time: the DEM steps between exchanges
  if (me == 0) recv_root(&m, sizeof(m), MPI_BYTE, tag_command, inter, timeout, "command");
  bcast(&m, sizeof(m), MPI_BYTE, local, timeout, "a command");
  times.wait += MPI_Wtime() - t0;
  step = m.step;
  flags = m.flags;
  if (m.cmd < 1 || m.cmd > 4) throw CouplingError("unknown command " + std::to_string(m.cmd) + " from the DEM side");
  return static_cast<Command>(m.cmd);
}

const std::vector<double> &CfdSession::receive_particles()
{
  int ndem = 0;
  MPI_Comm_remote_size(inter, &ndem);
  std::vector<double> empty;
  std::vector<int> none(ndem, 0);
  const double w0 = exchange_wait_seconds();
  coupler::exchange(inter, empty, none, records, counts, timeout, "receiving the particles");
  times.wait += exchange_wait_seconds() - w0;
  return records;
}

void CfdSession::send_samples(const std::vector<double> &samples)
{
  const int ndem = int(counts.size());
  std::vector<int> back(ndem);
  std::size_t total = 0;
  for (int p = 0; p < ndem; p++) {
    back[p] = counts[p] / particle_width * sample_width;
    total += back[p];
  }
  if (samples.size() != total)
    throw CouplingError("send_samples: " + std::to_string(samples.size()) + " values for " + std::to_string(total));
  std::vector<double> recv;
  std::vector<int> rc;
  const double w0 = exchange_wait_seconds();
  coupler::exchange(inter, samples, back, recv, rc, timeout, "returning the samples");
  times.wait += exchange_wait_seconds() - w0;
  times.exchanges++;
}

void CfdSession::send_ack(double time, std::int64_t step)
{
  const Ack a{time, step};
  if (me == 0) send_root(&a, sizeof(a), MPI_BYTE, tag_ack, inter, timeout, "the acknowledgement of a write");
}

}  // namespace coupler
}  // namespace jkrflow
