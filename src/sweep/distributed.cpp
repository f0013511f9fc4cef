#include "sweep/distributed.hpp"

#include <cstdlib>
#include <stdexcept>

#ifdef PRSLS_WITH_MPI
#include <mpi.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <map>
#endif

namespace prsls {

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

/// Rows travel as the case index (8 bytes) followed by the row's text.
void sendRow(long index, const std::string& row) {
  std::string message(sizeof index, '\0');
  std::memcpy(message.data(), &index, sizeof index);
  message += row;
  MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, kRowTag, MPI_COMM_WORLD);
}

std::pair<long, std::string> receiveRow(int source) {
  MPI_Status status;
  MPI_Probe(source, kRowTag, MPI_COMM_WORLD, &status);
  int size = 0;
  MPI_Get_count(&status, MPI_CHAR, &size);
  std::string message(static_cast<std::size_t>(size), '\0');
  MPI_Recv(message.data(), size, MPI_CHAR, status.MPI_SOURCE, kRowTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  long index = 0;
  std::memcpy(&index, message.data(), sizeof index);
  return {index, message.substr(sizeof index)};
}

}  // namespace

SweepOutcome runDistributedSweep(const SweepPlan& plan, const SweepOptions& options, bool* isWriter) {
  namespace fs = std::filesystem;
  MPI_Init(nullptr, nullptr);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  *isWriter = rank == 0;
  SweepOutcome outcome;
  outcome.cases = plan.caseCount();
  const long total = outcome.cases;
  const fs::path partial = fs::path(options.directory) / "sweep.csv.partial";
  const fs::path finished = fs::path(options.directory) / "sweep.csv";

  long start = 0;
  if (rank == 0) {
    // The writer prepares the partial file exactly as a single process would.
    fs::create_directories(options.directory);
    const std::string header = sweepHeader(plan);
    if (options.resume && fs::exists(partial)) {
      std::ifstream in(partial, std::ios::binary);
      std::string text((std::istreambuf_iterator<char>(in)), {});
      const auto headerEnd = text.find('\n');
      if (headerEnd != std::string::npos && text.substr(0, headerEnd) == header) {
        const std::size_t complete = text.rfind('\n') + 1;
        start = static_cast<long>(std::count(text.begin() + static_cast<long>(headerEnd) + 1,
                                             text.begin() + static_cast<long>(complete), '\n'));
        fs::resize_file(partial, complete);
      } else {
        start = -1;  // refused: every rank stops
      }
    } else {
      std::ofstream(partial, std::ios::binary | std::ios::trunc) << header << '\n';
    }
  }
  MPI_Bcast(&start, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  if (start < 0) {
    MPI_Finalize();
    throw std::runtime_error(partial.string() + " is not the partial result of this sweep (its header differs)");
  }
  outcome.resumedFrom = start;

  if (rank != 0) {
    for (long i = start + rank; i < total; i += size) sendRow(i, sweepRow(plan, i));
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Finalize();
    return outcome;
  }
  std::FILE* out = std::fopen(partial.c_str(), "ab");
  std::map<long, std::string> ready;
  long written = start;
  const auto drain = [&](bool wait) {
    for (;;) {
      int pending = 0;
      MPI_Iprobe(MPI_ANY_SOURCE, kRowTag, MPI_COMM_WORLD, &pending, MPI_STATUS_IGNORE);
      if (!pending && !(wait && !ready.count(written))) break;
      auto [index, row] = receiveRow(MPI_ANY_SOURCE);
      ready.emplace(index, std::move(row));
      if (!wait) continue;
      if (ready.count(written)) break;
    }
    while (ready.count(written)) {
      std::string row = ready[written] + "\n";
      if (row.find(",invalid: ") != std::string::npos || row.find(",failed: ") != std::string::npos) ++outcome.failed;
      std::fwrite(row.data(), 1, row.size(), out);
      std::fflush(out);
      ready.erase(written++);
      if (options.progress) options.progress(written, total);
    }
  };
  for (long i = start; i < total; i += size) {
    ready.emplace(i, sweepRow(plan, i));
    drain(false);
  }
  while (written < total) drain(true);
  std::fclose(out);
  fs::rename(partial, finished);
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return outcome;
}

#endif

}  // namespace prsls
