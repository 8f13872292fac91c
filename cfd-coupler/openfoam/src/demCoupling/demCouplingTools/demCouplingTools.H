/*---------------------------------------------------------------------------*\
Namespace
    Foam::demCouplingTools

Description
    Small helpers of the jkrflow coupling library: the first error of any
    rank, numbers with all their digits, the heap policy of the solver, and
    the message of a run-time selection that does not know a type.

SourceFiles
    demCouplingTools.C

\*---------------------------------------------------------------------------*/

#ifndef demCouplingTools_H
#define demCouplingTools_H

#include "dictionary.H"
#include "wordList.H"

#include <string>

namespace Foam
{
namespace demCouplingTools
{

//- The first non-empty of the messages of all ranks of MPI_COMM_WORLD (collective)
std::string firstError(const std::string& mine);

//- A number with all its digits (17 significant)
std::string number(double x);

//- Keep freed big blocks in the heap instead of returning them to the kernel (see the .C);
//  JKRFLOW_SYSTEM_MALLOC=1 keeps glibc's defaults
void reuseHeapBlocks();

//- The choices of a run-time selection table: those of `listed` it holds, in that (documented)
//  order, then any other it holds, sorted (types added by other libraries)
template<class Table>
wordList choices(const Table& table, const wordList& listed)
{
    wordList all;
    for (const word& t : listed)
    {
        if (table.found(t)) all.append(t);
    }
    for (const word& t : table.sortedToc())
    {
        if (!all.found(t)) all.append(t);
    }
    return all;
}

//- Exit with "keyword name is not one of: a b c" (the table's choices) for dict
template<class Table>
void unknownType
(
    const dictionary& dict,
    const word& keyword,
    const word& name,
    const Table& table,
    const wordList& listed
)
{
    std::string names;
    for (const word& t : choices(table, listed))
    {
        names += (names.empty() ? "" : " ") + t;
    }
    FatalIOErrorInFunction(dict)
        << keyword << ' ' << name << " is not one of: " << names.c_str() << exit(FatalIOError);
}

} // End namespace demCouplingTools
} // End namespace Foam

#endif
