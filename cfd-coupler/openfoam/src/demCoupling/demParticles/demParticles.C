/*---------------------------------------------------------------------------*\
    demParticles: the particle records of one exchange (see demParticles.H).
\*---------------------------------------------------------------------------*/

#include "demParticles.H"

#include <cmath>


Foam::demParticles::demParticles(const jkrflow::coupler::Setup& setup)
{
    for (int d = 0; d < 3; d++)
    {
        lo_[d] = setup.lo[d];
        hi_[d] = setup.hi[d];
        periodic_[d] = setup.periodic[d] != 0;
    }
}


Foam::point Foam::demParticles::wrap(point p) const
{
    for (int d = 0; d < 3; d++)
    {
        if (!periodic_[d]) continue;
        const double L = hi_[d] - lo_[d];
        p[d] -= L*std::floor((p[d] - lo_[d])/L);
    }
    return p;
}


void Foam::demParticles::reset(const std::vector<double>& records)
{
    namespace cpl = jkrflow::coupler;
    records_ = records;
    const label n = label(records_.size()/cpl::particle_width);
    positions_.setSize(n);
    cells_.setSize(n);
    clearance_.setSize(n);
    for (label k = 0; k < n; k++)
    {
        const double* r = record(k);
        positions_[k] = wrap(point(r[cpl::p_x], r[cpl::p_y], r[cpl::p_z]));
        cells_[k] = -1;
        clearance_[k] = -1;
    }
}
