/*---------------------------------------------------------------------------*\
    demCouplingTools: helpers of the coupling library (see demCouplingTools.H).
\*---------------------------------------------------------------------------*/

#include "demCouplingTools.H"

#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <malloc.h>
#include <vector>


std::string Foam::demCouplingTools::firstError(const std::string& mine)
{
    int n = int(mine.size()), nprocs = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
    std::vector<int> sizes(nprocs), displs(nprocs, 0);
    MPI_Allgather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD);
    for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + sizes[p - 1];
    std::string all(std::size_t(displs[nprocs - 1] + sizes[nprocs - 1]), ' ');
    MPI_Allgatherv(mine.data(), n, MPI_CHAR, &all[0], sizes.data(), displs.data(), MPI_CHAR, MPI_COMM_WORLD);
    for (int p = 0; p < nprocs; p++)
    {
        if (sizes[p] > 0) return all.substr(std::size_t(displs[p]), std::size_t(sizes[p]));
    }
    return std::string();
}


std::string Foam::demCouplingTools::number(double x)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}


// A field of a big mesh is tens of MB (a vector field of 2.45M cells: 59 MB). glibc serves each
// block above 32 MB with its own mmap and unmaps it when freed, so every temporary field of every
// step is page-faulted in and zeroed again by the kernel: on the paper's 4.9M-cell mesh, 2 ranks,
// a step took 37-42 s instead of 9 (cfd-coupler/openfoam/README.md). Kept in the heap, never
// trimmed and grown 256 MB at a time, the blocks are reused; the numbers are the same.
// JKRFLOW_SYSTEM_MALLOC=1 keeps glibc's defaults (or whatever MALLOC_* variables say).
void Foam::demCouplingTools::reuseHeapBlocks()
{
    const char* keep = std::getenv("JKRFLOW_SYSTEM_MALLOC");
    if (keep && *keep && std::strcmp(keep, "0") != 0) return;
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
    mallopt(M_TOP_PAD, 256 << 20);
}
