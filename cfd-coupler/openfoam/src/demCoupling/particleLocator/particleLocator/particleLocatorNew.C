/*---------------------------------------------------------------------------*\
    particleLocator::New: the run-time selection (see particleLocator.H).
\*---------------------------------------------------------------------------*/

#include "particleLocator.H"
#include "demCouplingTools.H"


Foam::autoPtr<Foam::particleLocator> Foam::particleLocator::New
(
    const fvMesh& mesh,
    const dictionary& dict
)
{
    const word name = dict.lookupOrDefault<word>("particleLocator", "faceWalk");
    const auto cstrIter = dictionaryConstructorTablePtr_->cfind(name);
    if (!cstrIter.found())
    {
        demCouplingTools::unknownType(dict, "particleLocator", name, *dictionaryConstructorTablePtr_, {"faceWalk"});
    }
    return autoPtr<particleLocator>(cstrIter()(mesh, dict));
}
