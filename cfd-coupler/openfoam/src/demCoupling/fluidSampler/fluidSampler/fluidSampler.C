/*---------------------------------------------------------------------------*\
    fluidSampler: the fluid samples at the particles (see fluidSampler.H).
\*---------------------------------------------------------------------------*/

#include "fluidSampler.H"

namespace Foam
{
    defineTypeNameAndDebug(fluidSampler, 0);
    defineRunTimeSelectionTable(fluidSampler, dictionary);
}


Foam::fluidSampler::fluidSampler(const fvMesh& mesh)
:
    mesh_(mesh)
{}


void Foam::fluidSampler::writeSettings(Ostream& os) const
{
    os  << "; fluidSampler " << type();
}
