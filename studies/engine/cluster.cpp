#include "studies/engine/cluster.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

#ifdef CLUTCHOPT_HAVE_MPI
#define OMPI_SKIP_MPICXX 1   // the C API only: no deprecated C++ bindings
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

// MPI is called through its profiling names (PMPI_*), which are the library's own: Debian's
// Ipopt links sequential MUMPS, whose libmumps_common_seq exports stub MPI_Init, MPI_Comm_rank
// and MPI_Finalize (rank 0, no-ops) that shadow OpenMPI's in the process; with the plain names
// every rank saw itself as rank 0.

namespace clutchopt::engine {
namespace {

[[maybe_unused]] constexpr int kWork = 1;
[[maybe_unused]] constexpr int kResults = 2;
[[maybe_unused]] constexpr int kStop = 3;

// Started by an MPI launcher? (OpenMPI sets OMPI_COMM_WORLD_SIZE, MPICH and PMIx-based
// launchers PMI_SIZE or PMIX_RANK.) A plain `clutchopt run` does not initialise MPI.
[[maybe_unused]] bool StartedByMpiLauncher() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

// A record's status byte in a results message.
constexpr std::uint8_t kRecordFailed = 0;
constexpr std::uint8_t kRecordDone = 1;
constexpr std::uint8_t kRecordStopped = 2;

// Messages are flat byte buffers: a chunk or a list of records has variable-length parts
// (inputs, outputs, error texts), which MPI derived datatypes describe poorly; packing by
// hand is a few lines and both ends are this file.
class Packer {
 public:
  template <typename T>
  void Put(const T& value) {
    const auto* bytes = reinterpret_cast<const char*>(&value);
    buffer_.insert(buffer_.end(), bytes, bytes + sizeof(T));
  }
  void PutDoubles(const std::vector<double>& values) {
    Put(static_cast<std::uint64_t>(values.size()));
    for (double x : values) Put(x);
  }
  void PutText(const std::string& text) {
    Put(static_cast<std::uint64_t>(text.size()));
    buffer_.insert(buffer_.end(), text.begin(), text.end());
  }
  const std::vector<char>& buffer() const { return buffer_; }

 private:
  std::vector<char> buffer_;
};

class Unpacker {
 public:
  explicit Unpacker(const std::vector<char>& buffer) : buffer_(buffer) {}
  template <typename T>
  T Get() {
    if (offset_ + sizeof(T) > buffer_.size()) throw std::runtime_error("MPI message too short");
    T value;
    std::memcpy(&value, buffer_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return value;
  }
  std::vector<double> GetDoubles() {
    const auto count = Get<std::uint64_t>();
    std::vector<double> values;
    values.reserve(count);
    for (std::uint64_t k = 0; k < count; ++k) values.push_back(Get<double>());
    return values;
  }
  std::string GetText() {
    const auto count = Get<std::uint64_t>();
    if (offset_ + count > buffer_.size()) throw std::runtime_error("MPI message too short");
    std::string text(buffer_.data() + offset_, count);
    offset_ += count;
    return text;
  }

 private:
  const std::vector<char>& buffer_;
  std::size_t offset_ = 0;
};

#ifdef CLUTCHOPT_HAVE_MPI
void Send(const std::vector<char>& buffer, int destination, int tag) {
  PMPI_Send(buffer.data(), static_cast<int>(buffer.size()), MPI_BYTE, destination, tag, MPI_COMM_WORLD);
}

// Receives a message already probed.
std::vector<char> Receive(const MPI_Status& probed) {
  int count = 0;
  PMPI_Get_count(&probed, MPI_BYTE, &count);
  std::vector<char> buffer(static_cast<std::size_t>(count));
  PMPI_Recv(buffer.data(), count, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return buffer;
}
#endif

[[noreturn, maybe_unused]] void NoMpi() { throw std::logic_error("clutchopt was built without MPI"); }

}  // namespace

Cluster::Cluster() {
#ifdef CLUTCHOPT_HAVE_MPI
  if (StartedByMpiLauncher()) {
    int provided = 0;
    PMPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    initialised_ = true;
    PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    PMPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
#endif
  busy_.assign(static_cast<std::size_t>(size_), false);
}

Cluster::~Cluster() {
#ifdef CLUTCHOPT_HAVE_MPI
  if (!initialised_) return;
  if (rank_ == 0) StopWorkers();
  PMPI_Finalize();
#endif
}

void Cluster::StopWorkers([[maybe_unused]] int abort_code) {
#ifdef CLUTCHOPT_HAVE_MPI
  if (stopped_ || !initialised_ || rank_ != 0) return;
  stopped_ = true;
  for (int worker = 1; worker < size_; ++worker)
    if (busy(worker)) PMPI_Abort(MPI_COMM_WORLD, abort_code);  // an error interrupted a round; no clean way out
  for (int worker = 1; worker < size_; ++worker) Send({}, worker, kStop);
#endif
}

void Cluster::SendWork([[maybe_unused]] int worker, [[maybe_unused]] const WorkChunk& chunk) {
#ifdef CLUTCHOPT_HAVE_MPI
  Packer packer;
  packer.Put(static_cast<std::int32_t>(chunk.section_index));
  packer.Put(static_cast<std::uint64_t>(chunk.ids.size()));
  for (std::size_t k = 0; k < chunk.ids.size(); ++k) {
    packer.Put(chunk.ids[k]);
    packer.PutDoubles(chunk.inputs[k]);
  }
  Send(packer.buffer(), worker, kWork);
  busy_[static_cast<std::size_t>(worker)] = true;
#else
  NoMpi();
#endif
}

bool Cluster::PollResults([[maybe_unused]] int& worker, [[maybe_unused]] std::vector<CaseRecord>& records) {
#ifdef CLUTCHOPT_HAVE_MPI
  int flag = 0;
  MPI_Status status;
  PMPI_Iprobe(MPI_ANY_SOURCE, kResults, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return false;
  const std::vector<char> buffer = Receive(status);
  worker = status.MPI_SOURCE;
  busy_[static_cast<std::size_t>(worker)] = false;
  Unpacker unpacker(buffer);
  const auto count = unpacker.Get<std::uint64_t>();
  records.clear();
  for (std::uint64_t k = 0; k < count; ++k) {
    CaseRecord record;
    record.id = unpacker.Get<std::int64_t>();
    const auto record_status = unpacker.Get<std::uint8_t>();  // as SendResults packs it
    record.done = record_status == kRecordDone;
    record.stopped = record_status == kRecordStopped;
    record.seconds = unpacker.Get<double>();
    record.error = unpacker.GetText();
    record.worker = unpacker.GetText();
    record.inputs = unpacker.GetDoubles();
    record.outputs = unpacker.GetDoubles();
    records.push_back(std::move(record));
  }
  return true;
#else
  NoMpi();
#endif
}

bool Cluster::ReceiveWork([[maybe_unused]] WorkChunk& chunk) {
#ifdef CLUTCHOPT_HAVE_MPI
  // Polls with short sleeps rather than a blocking MPI_Probe, which spins a core in OpenMPI
  // while rank 0 runs a single-run section or the other ranks finish a round.
  MPI_Status status;
  for (int flag = 0;;) {
    PMPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const std::vector<char> buffer = Receive(status);
  if (status.MPI_TAG == kStop) return false;
  Unpacker unpacker(buffer);
  chunk.section_index = unpacker.Get<std::int32_t>();
  const auto count = unpacker.Get<std::uint64_t>();
  chunk.ids.clear();
  chunk.inputs.clear();
  for (std::uint64_t k = 0; k < count; ++k) {
    chunk.ids.push_back(unpacker.Get<std::int64_t>());
    chunk.inputs.push_back(unpacker.GetDoubles());
  }
  return true;
#else
  NoMpi();
#endif
}

void Cluster::SendResults([[maybe_unused]] const std::vector<CaseRecord>& records) {
#ifdef CLUTCHOPT_HAVE_MPI
  Packer packer;
  packer.Put(static_cast<std::uint64_t>(records.size()));
  for (const CaseRecord& record : records) {
    packer.Put(record.id);
    // A case a stop cut short travels as such: rank 0 then does not record it (it would
    // have been a failed case that --resume keeps, not one it evaluates again).
    packer.Put(record.stopped ? kRecordStopped : record.done ? kRecordDone : kRecordFailed);
    packer.Put(record.seconds);
    packer.PutText(record.error);
    packer.PutText(record.worker);
    packer.PutDoubles(record.inputs);
    packer.PutDoubles(record.outputs);
  }
  Send(packer.buffer(), 0, kResults);
#else
  NoMpi();
#endif
}

}  // namespace clutchopt::engine
