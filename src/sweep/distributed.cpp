#include "prsls/sweep/distributed.hpp"

#include <cstdlib>
#include <stdexcept>

#ifdef PRSLS_WITH_MPI
#include <mpi.h>

#include <cstdio>
#include <algorithm>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <vector>

#include "prsls/scenario/input_error.hpp"
#include "prsls/sweep/sweep_csv.hpp"
#ifdef __linux__
#include <sched.h>
#endif
#endif

namespace prsls {

int mpiRankFromEnvironment() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (const char* value = std::getenv(name)) return std::atoi(value);
  return 0;
}

int mpiLocalRanksFromEnvironment() {
  for (const char* name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS"})
    if (const char* value = std::getenv(name)) return std::max(1, std::atoi(value));
  return 1;
}

bool launchedByMpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}

#ifndef PRSLS_WITH_MPI

bool builtWithMpi() { return false; }

SweepOutcome runDistributedSweep(const SweepPlan&, const SweepOptions&, bool*) {
  throw std::runtime_error("this prsls was built without MPI (install libopenmpi-dev and rebuild)");
}

#else

bool builtWithMpi() { return true; }

namespace {

constexpr int kRowTag = 1;    // worker -> writer: the rows of a finished block
constexpr int kBlockTag = 2;  // writer -> worker: the first case of its next block, or -1

/// Rows travel a block at a time, each as its case index and its length (8 bytes each)
/// followed by its text.
std::string packRows(const std::vector<std::pair<long, std::string>>& rows) {
  std::string message;
  for (const auto& [index, row] : rows) {
    const long length = static_cast<long>(row.size());
    message.append(reinterpret_cast<const char*>(&index), sizeof index);
    message.append(reinterpret_cast<const char*>(&length), sizeof length);
    message += row;
  }
  return message;
}

/// Receives one message of rows into `ready`; returns its sender.
int receiveRows(std::map<long, std::string>& ready) {
  MPI_Status status;
  MPI_Probe(MPI_ANY_SOURCE, kRowTag, MPI_COMM_WORLD, &status);
  int size = 0;
  MPI_Get_count(&status, MPI_CHAR, &size);
  std::string message(static_cast<std::size_t>(size), '\0');
  MPI_Recv(message.data(), size, MPI_CHAR, status.MPI_SOURCE, kRowTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  for (std::size_t at = 0; at + 2 * sizeof(long) <= message.size();) {
    long index = 0, length = 0;
    std::memcpy(&index, message.data() + at, sizeof index);
    std::memcpy(&length, message.data() + at + sizeof index, sizeof length);
    at += 2 * sizeof(long);
    ready.emplace(index, message.substr(at, static_cast<std::size_t>(length)));
    at += static_cast<std::size_t>(length);
  }
  return status.MPI_SOURCE;
}

void sendBlock(long first, int worker) { MPI_Send(&first, 1, MPI_LONG, worker, kBlockTag, MPI_COMM_WORLD); }

long receiveBlock() {
  long first = -1;
  MPI_Recv(&first, 1, MPI_LONG, 0, kBlockTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return first;
}

/// A worker rank: computes the blocks the writer hands it and sends their rows back. It holds
/// two blocks, so it computes one while the writer answers for the other.
void work(const SweepPlan& plan, long total, long blockSize) {
  std::deque<long> blocks;
  for (int i = 0; i < 2; ++i)
    if (const long first = receiveBlock(); first >= 0) blocks.push_back(first);
  long replies = 0;  // blocks asked for and not yet received
  bool more = blocks.size() == 2;
  std::string sending;
  MPI_Request sent = MPI_REQUEST_NULL;
  while (!blocks.empty() || replies > 0) {
    if (blocks.empty()) {
      const long first = receiveBlock();
      --replies;
      if (first >= 0) blocks.push_back(first);
      continue;
    }
    const long first = blocks.front();
    blocks.pop_front();
    std::vector<std::pair<long, std::string>> rows;
    for (long i = first; i < std::min(total, first + blockSize); ++i) rows.emplace_back(i, sweepRow(plan, i));
    MPI_Wait(&sent, MPI_STATUS_IGNORE);  // the last block's rows have left
    sending = packRows(rows);
    MPI_Isend(sending.data(), static_cast<int>(sending.size()), MPI_CHAR, 0, kRowTag, MPI_COMM_WORLD, &sent);
    ++replies;  // every block of rows is answered with the next block or -1
    // Take the answers that have arrived; the writer says -1 once every block is out.
    while (more && replies > 0) {
      int arrived = 0;
      MPI_Iprobe(0, kBlockTag, MPI_COMM_WORLD, &arrived, MPI_STATUS_IGNORE);
      if (!arrived) break;
      const long next = receiveBlock();
      --replies;
      if (next >= 0)
        blocks.push_back(next);
      else
        more = false;
    }
  }
  MPI_Wait(&sent, MPI_STATUS_IGNORE);
}

/// mpirun binds each rank to a core of its own, so the writer, which draws the statistics and
/// pictures on this node's cores once the sweep is done (`mpiLocalRanksFromEnvironment()`
/// threads and gnuplot processes), would have them all on its one core. Collective: every rank
/// gives its cores, and the writer takes those of its node's ranks, which are then done.
void takeTheNodesCores(int rank) {
#ifdef __linux__
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &node);
  cpu_set_t mine, union_;
  CPU_ZERO(&mine);
  CPU_ZERO(&union_);
  if (sched_getaffinity(0, sizeof mine, &mine) != 0) CPU_ZERO(&mine);
  constexpr int kWords = static_cast<int>(sizeof(cpu_set_t) / sizeof(unsigned long));
  MPI_Reduce(&mine, &union_, kWords, MPI_UNSIGNED_LONG, MPI_BOR, 0, node);
  if (rank == 0 && CPU_COUNT(&union_) > CPU_COUNT(&mine)) sched_setaffinity(0, sizeof union_, &union_);
  MPI_Comm_free(&node);
#else
  (void)rank;
#endif
}

}  // namespace

SweepOutcome runDistributedSweep(const SweepPlan& plan, const SweepOptions& options, bool* isWriter) {
  MPI_Init(nullptr, nullptr);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  *isWriter = rank == 0;
  SweepOutcome outcome;
  outcome.cases = plan.caseCount();
  const long total = outcome.cases;

  // The writer opens the file exactly as a single process would, and tells the others where
  // to start (or that the resume is refused: −1).
  std::unique_ptr<SweepCsv> csv;
  std::string refusal;
  long start = 0;
  if (rank == 0) {
    try {
      csv = std::make_unique<SweepCsv>(options.directory, plan, sweepHeader(plan), options.resume);
      start = csv->finished() ? total : csv->kept();
    } catch (const std::exception& error) {
      refusal = error.what();
      start = -1;
    }
  }
  MPI_Bcast(&start, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  if (start < 0) {
    MPI_Finalize();
    if (rank == 0) throw InputError("", 0, "--resume", refusal);
    return outcome;
  }
  outcome.resumedFrom = start;

  // Blocks of consecutive cases, handed out as ranks ask: the writer, which also takes the
  // rows in and writes them, computes fewer than the others without anyone deciding how many.
  const long blockSize = std::clamp((total - start) / (64L * size), 1L, 16L);
  if (rank != 0) {
    work(plan, total, blockSize);
    takeTheNodesCores(rank);
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Finalize();
    return outcome;
  }
  long next = start;  // the first case not yet handed out
  const auto handOut = [&] {
    const long first = next < total ? next : -1;
    if (first >= 0) next = std::min(total, next + blockSize);
    return first;
  };
  std::map<long, std::string> ready;
  long written = start;
  std::vector<std::string> batch;
  // Takes the rows that have arrived (all of them, or until row `written` is there when
  // `wait`), answering each message with a block, and writes every row that is next.
  const auto drain = [&](bool wait) {
    for (;;) {
      int pending = 0;
      MPI_Iprobe(MPI_ANY_SOURCE, kRowTag, MPI_COMM_WORLD, &pending, MPI_STATUS_IGNORE);
      if (!pending && !(wait && !ready.count(written))) break;
      sendBlock(handOut(), receiveRows(ready));
      if (wait && ready.count(written)) break;
    }
    batch.clear();
    for (auto found = ready.find(written); found != ready.end() && found->first == written;
         found = ready.erase(found), ++written) {
      if (isFailedRow(found->second)) ++outcome.failed;
      batch.push_back(std::move(found->second));
    }
    if (batch.empty()) return;
    csv->append(batch);
    if (options.progress) options.progress(written, total);
  };
  try {
    for (int worker = 1; worker < size; ++worker)
      for (int i = 0; i < 2; ++i) sendBlock(handOut(), worker);
    while (written < total) {
      if (const long first = handOut(); first >= 0) {
        for (long i = first; i < std::min(total, first + blockSize); ++i) {
          ready.emplace(i, sweepRow(plan, i));
          drain(false);
        }
      } else {
        drain(true);
      }
    }
    csv->finish();
    releaseFreedMemory();
  } catch (const std::exception& error) {
    // MPI_Abort ends the other ranks with this one; the partial keeps its whole rows for --resume.
    std::fprintf(stderr, "prsls: %s\n", error.what());
    MPI_Abort(MPI_COMM_WORLD, 3);
  }
  takeTheNodesCores(rank);
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return outcome;
}

#endif

}  // namespace prsls
