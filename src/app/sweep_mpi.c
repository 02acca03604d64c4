/* sweep_mpi.c - the MPI module of ptsim (ptsim_mpi.so): the only code that links Open MPI.
 *
 * ptsim does not link MPI, so an ordinary start pays nothing for it. When `ptsim sweep` sees
 * that it was started by mpirun or srun (OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_RANK in the
 * environment) it loads this module with dlopen from the folder of libptsim_app and calls
 * ptsim_mpi_init, which starts MPI and fills a pt_sweep_comm with MPI_COMM_WORLD's rank and size
 * and three blocking transfers; pt_sweep_run does the rest. ptsim_mpi_finish ends MPI (or, after
 * a failure on one rank, aborts every rank so that none waits for a message that will not come).
 * Messages are sent in pieces of at most 1 GiB (MPI counts are int).
 */
#include "pt/pt_sweep.h"

#include <mpi.h>
#include <stddef.h>

#define PIECE ((size_t)1 << 30)

static int mpi_send(void *ctx, int dest, const void *buf, size_t n)
{
    (void)ctx;
    const char *p = buf;
    for (size_t at = 0; at < n || n == 0; at += PIECE) {
        int len = (int)(n - at < PIECE ? n - at : PIECE);
        if (MPI_Send(p + at, len, MPI_BYTE, dest, 0, MPI_COMM_WORLD) != MPI_SUCCESS) return -1;
        if (n == 0) break;
    }
    return 0;
}

static int mpi_recv(void *ctx, int src, void *buf, size_t n)
{
    (void)ctx;
    char *p = buf;
    for (size_t at = 0; at < n || n == 0; at += PIECE) {
        int len = (int)(n - at < PIECE ? n - at : PIECE);
        if (MPI_Recv(p + at, len, MPI_BYTE, src, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE) != MPI_SUCCESS) return -1;
        if (n == 0) break;
    }
    return 0;
}

static int mpi_bcast(void *ctx, void *buf, size_t n)
{
    (void)ctx;
    if (n > PIECE) return -1;
    return MPI_Bcast(buf, (int)n, MPI_BYTE, 0, MPI_COMM_WORLD) == MPI_SUCCESS ? 0 : -1;
}

int ptsim_mpi_init(pt_sweep_comm *comm);
void ptsim_mpi_finish(int failed);

/* Starts MPI; 0 on success with comm filled. */
int ptsim_mpi_init(pt_sweep_comm *comm)
{
    int provided = 0;
    /* pt_sweep_run calls MPI from the thread that called it only */
    if (MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) return -1;
    MPI_Comm_rank(MPI_COMM_WORLD, &comm->rank);
    MPI_Comm_size(MPI_COMM_WORLD, &comm->size);
    comm->ctx = NULL;
    comm->send = mpi_send;
    comm->recv = mpi_recv;
    comm->bcast = mpi_bcast;
    return 0;
}

/* Ends MPI: MPI_Finalize, or MPI_Abort with the exit code when failed is non-zero. */
void ptsim_mpi_finish(int failed)
{
    if (failed)
        MPI_Abort(MPI_COMM_WORLD, failed);
    else
        MPI_Finalize();
}
