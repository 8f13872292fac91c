/*---------------------------------------------------------------------------*\
    dividedVoidFraction: 29 sub-volumes per particle (see dividedVoidFraction.H).
\*---------------------------------------------------------------------------*/

#include "dividedVoidFraction.H"
#include "addToRunTimeSelectionTable.H"

#include <mpi.h>

#include <cmath>
#include <unordered_map>

namespace Foam
{
    defineTypeNameAndDebug(dividedVoidFraction, 0);
    addToRunTimeSelectionTable(voidFraction, dividedVoidFraction, dictionary);
}


Foam::dividedVoidFraction::dividedVoidFraction(const fvMesh& mesh, const dictionary& dict)
:
    voidFraction(mesh, dict)
{
    // Zhao & Shan's divided sphere: the centre and, on two shells, the 6 axis points and the 8
    // points at polar angles pi/4, 3pi/4 and azimuths pi/4 .. 7pi/4, each carrying V_p/29.
    offsets_.push_back(Foam::vector::zero);
    const double shells[2] = {0.623926, 0.917902};
    const double h = std::sqrt(0.5);
    for (double s : shells)
    {
        for (int a = 0; a < 3; a++)
        {
            for (double sign : {-1.0, 1.0})
            {
                Foam::vector e(Foam::vector::zero);
                e[a] = sign*s;
                offsets_.push_back(e);
            }
        }
        for (double z : {h, -h})
        {
            for (int k = 0; k < 4; k++)
            {
                const double phi = M_PI/4 + k*M_PI/2;
                offsets_.push_back(s*Foam::vector(h*std::cos(phi), h*std::sin(phi), z));
            }
        }
    }
}


void Foam::dividedVoidFraction::depositParticles
(
    const demParticles& particles,
    const particleLocator& locator
)
{
    const int nSub = nShares;
    const Foam::vector& tieBreak = particleLocator::tieBreak;
    const label n = particles.size();
    found_.assign(std::size_t(n), 0);
    for (label k = 0; k < n; k++)
    {
        const point& x0 = particles.position(k);
        const double rad = particles.radius(k);
        const label c0 = particles.cell(k);
        const double vSub = 4.0/3.0*M_PI*rad*rad*rad/nSub;
        // The force and the drag coefficient go with the sub-volumes, like the volume.
        const Foam::vector fSub = particles.force(k)/nSub;
        const double kSub = particles.dragCoeff(k)/nSub;
        if (c0 >= 0 && particles.clearance(k) > rad*(1.0 + 4e-9))   // (located: x0 + 1e-9 rad tieBreak)
        {
            // The whole sphere is in its centre's cell (the common case for cells larger than the
            // particles): no search for the sub-points.
            Vp_[c0] += nSub*vSub;
            Fp_[c0] += nSub*fSub;
            Kp_[c0] += particles.dragCoeff(k);
            found_[k] = nSub;
            continue;
        }
        // Only the face planes of c0 the sphere reaches can put a sub-point elsewhere: most
        // sub-points are placed by those (1 to 3) distances without a walk.
        if (c0 >= 0) locator.reached(x0 + 1e-9*rad*tieBreak, c0, rad, near_);
        for (const Foam::vector& off : offsets_)
        {
            bool inC0 = c0 >= 0;
            for (std::size_t j = 0; j < near_.size() && inC0 && mag(off) > 0; j++)
            {
                inC0 = near_[j].second + rad*(near_[j].first & off) <= 0;
            }
            scalar unused;
            const label c = inC0 ? c0 : locator.locate(particles.wrap(x0 + rad*(off + 1e-9*tieBreak)), c0, unused);
            if (c < 0) continue;
            Vp_[c] += vSub;
            Fp_[c] += fSub;
            Kp_[c] += kSub;
            found_[k]++;
        }
    }
}


void Foam::dividedVoidFraction::completeDeposits(const demParticles& particles)
{
    // Sub-points outside the whole mesh (beyond a wall) go to the centre's cell. A rank that
    // holds only part of a particle's points reports its count, so the centre's rank knows how
    // many no rank holds; only such boundary particles are exchanged.
    const int nSub = nShares;
    const label n = particles.size();
    std::vector<double> partial;
    for (label k = 0; k < n; k++)
    {
        if (found_[k] > 0 && found_[k] < nSub)
        {
            partial.push_back(double(particles.id(k)));
            partial.push_back(found_[k]);
        }
    }
    int nmine = int(partial.size()), nprocs = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
    std::vector<int> counts(nprocs), displs(nprocs, 0);
    MPI_Allgather(&nmine, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
    std::vector<double> all(displs[nprocs - 1] + counts[nprocs - 1] + 1);
    MPI_Allgatherv(partial.data(), nmine, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE,
                   MPI_COMM_WORLD);
    std::unordered_map<long, int> held;
    for (std::size_t m = 0; m + 1 < all.size(); m += 2) held[long(all[m])] += int(all[m + 1]);
    for (label k = 0; k < n; k++)
    {
        const label c0 = particles.cell(k);
        if (c0 < 0 || found_[k] == nSub) continue;
        const int missing = nSub - held[particles.id(k)];
        const double rad = particles.radius(k);
        Vp_[c0] += missing*4.0/3.0*M_PI*rad*rad*rad/nSub;
        Fp_[c0] += missing*particles.force(k)/nSub;
        Kp_[c0] += missing*particles.dragCoeff(k)/nSub;
    }
}
