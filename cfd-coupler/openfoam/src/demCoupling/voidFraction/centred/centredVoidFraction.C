/*---------------------------------------------------------------------------*\
    centredVoidFraction: each particle in its centre's cell (see centredVoidFraction.H).
\*---------------------------------------------------------------------------*/

#include "centredVoidFraction.H"
#include "addToRunTimeSelectionTable.H"

#include <cmath>

namespace Foam
{
    defineTypeNameAndDebug(centredVoidFraction, 0);
    addToRunTimeSelectionTable(voidFraction, centredVoidFraction, dictionary);
}


Foam::centredVoidFraction::centredVoidFraction(const fvMesh& mesh, const dictionary& dict)
:
    voidFraction(mesh, dict)
{}


void Foam::centredVoidFraction::depositParticles(const demParticles& particles, const particleLocator&)
{
    const int nSub = nShares;
    for (label k = 0; k < particles.size(); k++)
    {
        const label c0 = particles.cell(k);
        if (c0 < 0) continue;
        // All the shares in one cell: divided's numbers for a sphere clear of its cell's faces
        const double rad = particles.radius(k);
        const double vSub = 4.0/3.0*M_PI*rad*rad*rad/nSub;
        const Foam::vector fSub = particles.force(k)/nSub;
        Vp_[c0] += nSub*vSub;
        Fp_[c0] += nSub*fSub;
        Kp_[c0] += particles.dragCoeff(k);
    }
}
