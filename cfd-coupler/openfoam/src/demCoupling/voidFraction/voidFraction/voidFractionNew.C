/*---------------------------------------------------------------------------*\
    voidFraction::New: the run-time selection (see voidFraction.H).
\*---------------------------------------------------------------------------*/

#include "voidFraction.H"
#include "demCouplingTools.H"


Foam::autoPtr<Foam::voidFraction> Foam::voidFraction::New
(
    const fvMesh& mesh,
    const dictionary& dict
)
{
    const word name = dict.lookupOrDefault<word>("volumeFraction", "divided");
    const auto cstrIter = dictionaryConstructorTablePtr_->cfind(name);
    if (!cstrIter.found())
    {
        demCouplingTools::unknownType
        (
            dict, "volumeFraction", name, *dictionaryConstructorTablePtr_, {"divided", "centred"}
        );
    }
    return autoPtr<voidFraction>(cstrIter()(mesh, dict));
}
