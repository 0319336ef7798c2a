#pragma once
// MPI for mission-planner (issue 17 part 3), compiled when riskplan is configured with
// RISKPLAN_MPI (on by default when Debian's libopenmpi-dev is found). Without it, under one rank,
// or when started by hand rather than by an MPI launcher, every function here behaves as a single
// process: rank 0 of 1.

#include <cstddef>

#include <vector>

#include "riskplan/api/study.hpp"
#include "riskplan/core/grid.hpp"
#include "riskplan/risk/evaluators/risk_map.hpp"

namespace riskplan::cli::mpi {

/// Initialises MPI for the process's lifetime (MPI_Init / MPI_Finalize) when an MPI launcher
/// (mpirun, srun) started the process; a no-op otherwise and without MPI.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

/// This process's rank and the number of ranks (0 and 1 without MPI).
int rank();
int size();

/// Sends a tile to rank `to` (blocking). Throws Error on an MPI failure.
void send_tile(const RiskMapTile& tile, int to);
/// Receives the next tile rank `from` sends, on the lattice of `map`. Throws Error on an MPI
/// failure or a malformed message.
RiskMapTile receive_tile(int from, const GridGeometry& map);

/// The rows of a distributed study (api::StudyRequest::rank/ranks) on rank 0: every rank's rows,
/// in study order (stably by combination), bit for bit as computed; the other ranks send theirs
/// to rank 0 and get none back. Under one rank, `own` as it is. Throws Error on an MPI failure.
std::vector<api::StudyRow> gather_study_rows(std::vector<api::StudyRow> own);

/// Ends every rank with `code` after an error on one of them (MPI_Abort), so that no rank waits
/// for a tile that will never come; a no-op under one rank.
void abort_all(int code);

}  // namespace riskplan::cli::mpi
