#include "mpi_session.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "riskplan/core/error.hpp"

#ifdef RISKPLAN_HAVE_MPI
#include <mpi.h>
#endif

namespace riskplan::cli::mpi {

#ifdef RISKPLAN_HAVE_MPI

// The calls go to the PMPI_ entry points, which every MPI library has under the same semantics:
// Ipopt links Debian's sequential MUMPS, whose libdmumps_seq defines dummy C functions MPI_Init,
// MPI_Comm_rank and MPI_Finalize, and the dynamic linker may bind those names to it instead of
// to Open MPI.
namespace {
constexpr int kTileTag = 17;
constexpr std::size_t kGridsPerTile = 11;  // 4 risk, 4 lost mass, total, final, no-fly

std::vector<Grid<double>*> grids_of(RiskMapTile& t) {
  std::vector<Grid<double>*> g;
  for (auto& r : t.risk_per_h)
    g.push_back(&r);
  for (auto& l : t.lost_mass)
    g.push_back(&l);
  g.push_back(&t.total_per_h);
  g.push_back(&t.final_per_h);
  g.push_back(&t.no_fly);
  return g;
}
}  // namespace

// Whether a launcher started this process as one rank of a job: Open MPI's mpirun sets
// OMPI_COMM_WORLD_SIZE, PMIx launchers PMIX_RANK, MPICH's and Slurm's PMI launchers PMI_RANK.
// Started by hand, mission-planner stays one process and does not initialise MPI (a singleton
// MPI_Init would cost a few tenths of a second on every call and start Open MPI's daemons).
bool launched_as_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    if (std::getenv(name))
      return true;
  }
  return false;
}

bool initialised() {
  int flag = 0;
  PMPI_Initialized(&flag);
  int finalised = 0;
  PMPI_Finalized(&finalised);
  return flag != 0 && finalised == 0;
}

Session::Session(int& argc, char**& argv) {
  if (launched_as_rank())
    PMPI_Init(&argc, &argv);
}
Session::~Session() {
  if (initialised())
    PMPI_Finalize();
}

int rank() {
  int r = 0;
  if (initialised())
    PMPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int size() {
  int n = 1;
  if (initialised())
    PMPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

void send_tile(const RiskMapTile& tile, int to) {
  RiskMapTile copy = tile;  // grids_of takes non-const grids; the copy is sent as it is
  const std::size_t cells = tile.window.rows * tile.window.cols;
  std::vector<double> buffer{
      static_cast<double>(tile.window.row), static_cast<double>(tile.window.col),
      static_cast<double>(tile.window.rows), static_cast<double>(tile.window.cols)};
  buffer.reserve(4 + kGridsPerTile * cells);
  for (Grid<double>* g : grids_of(copy))
    buffer.insert(buffer.end(), g->values().begin(), g->values().end());
  if (PMPI_Send(buffer.data(), static_cast<int>(buffer.size()), MPI_DOUBLE, to, kTileTag,
                MPI_COMM_WORLD) != MPI_SUCCESS)
    throw Error("MPI: cannot send a risk map tile to rank " + std::to_string(to));
}

RiskMapTile receive_tile(int from, const GridGeometry& map) {
  MPI_Status status;
  if (PMPI_Probe(from, kTileTag, MPI_COMM_WORLD, &status) != MPI_SUCCESS)
    throw Error("MPI: no risk map tile from rank " + std::to_string(from));
  int count = 0;
  PMPI_Get_count(&status, MPI_DOUBLE, &count);
  std::vector<double> buffer(static_cast<std::size_t>(count));
  if (PMPI_Recv(buffer.data(), count, MPI_DOUBLE, from, kTileTag, MPI_COMM_WORLD,
                MPI_STATUS_IGNORE) != MPI_SUCCESS ||
      buffer.size() < 4)
    throw Error("MPI: cannot receive a risk map tile from rank " + std::to_string(from));
  RiskMapTile t;
  t.window = {static_cast<std::size_t>(buffer[0]), static_cast<std::size_t>(buffer[1]),
              static_cast<std::size_t>(buffer[2]), static_cast<std::size_t>(buffer[3])};
  const std::size_t cells = t.window.rows * t.window.cols;
  GridGeometry g;
  try {
    g = window_geometry(map, t.window);
  } catch (const InputError& e) {
    throw Error("MPI: risk map tile from rank " + std::to_string(from) + ": " + e.what());
  }
  if (buffer.size() != 4 + kGridsPerTile * cells)
    throw Error("MPI: malformed risk map tile from rank " + std::to_string(from));
  std::size_t at = 4;
  for (Grid<double>* grid : grids_of(t)) {
    *grid = Grid<double>(g, std::vector<double>(buffer.begin() + static_cast<long>(at),
                                                buffer.begin() + static_cast<long>(at + cells)));
    at += cells;
  }
  return t;
}

namespace {
constexpr int kRowsTag = 18;

// Study rows as bytes: every number copied as its bits, every string and list with its length.
class Bytes {
 public:
  template <class T>
  void put(const T& value) {
    const auto* p = reinterpret_cast<const char*>(&value);
    data_.insert(data_.end(), p, p + sizeof(T));
  }
  void put(const std::string& text) {
    put(static_cast<std::uint64_t>(text.size()));
    data_.insert(data_.end(), text.begin(), text.end());
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, data_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::string text() {
    const auto n = static_cast<std::size_t>(get<std::uint64_t>());
    need(n);
    std::string out(data_.data() + at_, n);
    at_ += n;
    return out;
  }
  bool done() const { return at_ == data_.size(); }
  std::vector<char>& data() { return data_; }

 private:
  void need(std::size_t n) const {
    if (n > data_.size() - at_)
      throw Error("MPI: malformed study rows from another rank");
  }
  std::vector<char> data_;
  std::size_t at_ = 0;
};

Bytes rows_to_bytes(const std::vector<api::StudyRow>& rows) {
  Bytes b;
  for (const api::StudyRow& r : rows) {
    b.put(static_cast<std::uint64_t>(r.combination));
    for (const std::string* t :
         {&r.vehicle, &r.trajectory, &r.method, &r.event, &r.infeasible_reason, &r.error})
      b.put(*t);
    b.put(static_cast<std::uint64_t>(r.parameters.size()));
    for (const double p : r.parameters)
      b.put(p);
    b.put(r.fatalities_per_mission);
    b.put(r.fatalities_per_flight_hour);
    b.put(r.duration_s);
    b.put(static_cast<std::uint8_t>(r.feasible));
  }
  return b;
}

void rows_from_bytes(Bytes& b, std::vector<api::StudyRow>& out) {
  while (!b.done()) {
    api::StudyRow r;
    r.combination = static_cast<std::size_t>(b.get<std::uint64_t>());
    for (std::string* t :
         {&r.vehicle, &r.trajectory, &r.method, &r.event, &r.infeasible_reason, &r.error})
      *t = b.text();
    const auto n = static_cast<std::size_t>(b.get<std::uint64_t>());
    for (std::size_t i = 0; i < n; ++i)
      r.parameters.push_back(b.get<double>());
    r.fatalities_per_mission = b.get<double>();
    r.fatalities_per_flight_hour = b.get<double>();
    r.duration_s = b.get<double>();
    r.feasible = b.get<std::uint8_t>() != 0;
    out.push_back(std::move(r));
  }
}
}  // namespace

std::vector<api::StudyRow> gather_study_rows(std::vector<api::StudyRow> own) {
  if (size() == 1)
    return own;
  if (rank() != 0) {
    Bytes b = rows_to_bytes(own);
    if (PMPI_Send(b.data().data(), static_cast<int>(b.data().size()), MPI_CHAR, 0, kRowsTag,
                  MPI_COMM_WORLD) != MPI_SUCCESS)
      throw Error("MPI: cannot send study rows to rank 0");
    return {};
  }
  for (int from = 1; from < size(); ++from) {
    MPI_Status status;
    int count = 0;
    if (PMPI_Probe(from, kRowsTag, MPI_COMM_WORLD, &status) != MPI_SUCCESS ||
        PMPI_Get_count(&status, MPI_CHAR, &count) != MPI_SUCCESS)
      throw Error("MPI: no study rows from rank " + std::to_string(from));
    Bytes b;
    b.data().resize(static_cast<std::size_t>(count));
    if (PMPI_Recv(b.data().data(), count, MPI_CHAR, from, kRowsTag, MPI_COMM_WORLD,
                  MPI_STATUS_IGNORE) != MPI_SUCCESS)
      throw Error("MPI: cannot receive study rows from rank " + std::to_string(from));
    rows_from_bytes(b, own);
  }
  std::stable_sort(own.begin(), own.end(), [](const api::StudyRow& a, const api::StudyRow& b) {
    return a.combination < b.combination;
  });
  return own;
}

void abort_all(int code) {
  if (size() > 1)
    PMPI_Abort(MPI_COMM_WORLD, code);
}

#else

Session::Session(int&, char**&) {}
Session::~Session() = default;
int rank() {
  return 0;
}
int size() {
  return 1;
}
void send_tile(const RiskMapTile&, int to) {
  throw Error("MPI: built without MPI, cannot send to rank " + std::to_string(to));
}
RiskMapTile receive_tile(int from, const GridGeometry&) {
  throw Error("MPI: built without MPI, cannot receive from rank " + std::to_string(from));
}
std::vector<api::StudyRow> gather_study_rows(std::vector<api::StudyRow> own) {
  return own;
}
void abort_all(int) {}

#endif

}  // namespace riskplan::cli::mpi
