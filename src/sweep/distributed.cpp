#include "prsls/sweep/distributed.hpp"

#include <cstdlib>
#include <stdexcept>

#ifdef PRSLS_WITH_MPI
#include <mpi.h>

#include <cstdio>
#include <algorithm>
#include <cstring>
#include <map>
#include <memory>

#include "prsls/scenario/input_error.hpp"
#include "prsls/sweep/sweep_csv.hpp"
#endif

namespace prsls {

int mpiRankFromEnvironment() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (const char* value = std::getenv(name)) return std::atoi(value);
  return 0;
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

constexpr int kRowTag = 1;

/// Rows travel a few at a time, each as its case index and its length (8 bytes each) followed
/// by its text.
void sendRows(const std::vector<std::pair<long, std::string>>& rows) {
  std::string message;
  for (const auto& [index, row] : rows) {
    const long length = static_cast<long>(row.size());
    message.append(reinterpret_cast<const char*>(&index), sizeof index);
    message.append(reinterpret_cast<const char*>(&length), sizeof length);
    message += row;
  }
  MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, kRowTag, MPI_COMM_WORLD);
}

/// Receives one message of rows into `ready`.
void receiveRows(std::map<long, std::string>& ready) {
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

  // A few rows a message: fewer messages for the writer to take between its own cases.
  const long rowsPerMessage = std::clamp((total - start) / (64L * size), 1L, 16L);
  if (rank != 0) {
    std::vector<std::pair<long, std::string>> rows;
    for (long i = start + rank; i < total; i += size) {
      rows.emplace_back(i, sweepRow(plan, i));
      if (static_cast<long>(rows.size()) == rowsPerMessage || i + size >= total) {
        sendRows(rows);
        rows.clear();
      }
    }
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Finalize();
    return outcome;
  }
  std::map<long, std::string> ready;
  long written = start;
  std::vector<std::string> batch;
  const auto drain = [&](bool wait) {
    for (;;) {
      int pending = 0;
      MPI_Iprobe(MPI_ANY_SOURCE, kRowTag, MPI_COMM_WORLD, &pending, MPI_STATUS_IGNORE);
      if (!pending && !(wait && !ready.count(written))) break;
      receiveRows(ready);
      if (wait && ready.count(written)) break;
    }
    batch.clear();
    for (auto found = ready.find(written); found != ready.end() && found->first == written;
         found = ready.erase(found), ++written) {
      if (found->second.find(",invalid: ") != std::string::npos || found->second.find(",failed: ") != std::string::npos)
        ++outcome.failed;
      batch.push_back(std::move(found->second));
    }
    if (batch.empty()) return;
    csv->append(batch);
    if (options.progress) options.progress(written, total);
  };
  try {
    for (long i = start; i < total; i += size) {
      ready.emplace(i, sweepRow(plan, i));
      drain(false);
    }
    while (written < total) drain(true);
    csv->finish();
    releaseFreedMemory();
  } catch (const std::exception& error) {
    // MPI_Abort ends the other ranks with this one; the partial keeps its whole rows for --resume.
    std::fprintf(stderr, "prsls: %s\n", error.what());
    MPI_Abort(MPI_COMM_WORLD, 3);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return outcome;
}

#endif

}  // namespace prsls
