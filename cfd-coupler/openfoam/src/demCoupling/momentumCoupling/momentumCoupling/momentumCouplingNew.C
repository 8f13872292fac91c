/*---------------------------------------------------------------------------*\
    momentumCoupling::New: the run-time selection (see momentumCoupling.H).
\*---------------------------------------------------------------------------*/

#include "momentumCoupling.H"
#include "demCouplingTools.H"


Foam::autoPtr<Foam::momentumCoupling> Foam::momentumCoupling::New
(
    const fvMesh& mesh,
    const dictionary& dict
)
{
    const word name = dict.lookupOrDefault<word>("momentumCoupling", "implicit");
    const auto cstrIter = dictionaryConstructorTablePtr_->cfind(name);
    if (!cstrIter.found())
    {
        demCouplingTools::unknownType
        (
            dict, "momentumCoupling", name, *dictionaryConstructorTablePtr_, {"explicit", "implicit"}
        );
    }
    return autoPtr<momentumCoupling>(cstrIter()(mesh, dict));
}
