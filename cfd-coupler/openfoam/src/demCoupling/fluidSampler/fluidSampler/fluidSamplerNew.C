/*---------------------------------------------------------------------------*\
    fluidSampler::New: the run-time selection (see fluidSampler.H).
\*---------------------------------------------------------------------------*/

#include "fluidSampler.H"
#include "demCouplingTools.H"


Foam::autoPtr<Foam::fluidSampler> Foam::fluidSampler::New
(
    const fvMesh& mesh,
    const dictionary& dict
)
{
    const word name = dict.lookupOrDefault<word>("fluidSampler", "cellPoint");
    const auto cstrIter = dictionaryConstructorTablePtr_->cfind(name);
    if (!cstrIter.found())
    {
        demCouplingTools::unknownType(dict, "fluidSampler", name, *dictionaryConstructorTablePtr_, {"cellPoint"});
    }
    return autoPtr<fluidSampler>(cstrIter()(mesh, dict));
}
