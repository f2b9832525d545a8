#include "runtime/campaign/campaign_mpi.h"

#include <mpi.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "runtime/campaign/campaign_results.h"
#include "runtime/common/errors.h"
#include "runtime/common/parallel_for.h"
#include "runtime/io/yaml_input.h"

namespace heli {
namespace {

// Worker -> rank 0: a request for the next run, carrying the previous run's outcome:
// "N" (none yet), "R" + the run's row of runs.csv, or "E" + an error message.
constexpr int kTagRequest = 1;
// Rank 0 -> worker: the run to fly (int64), or -1: stop.
constexpr int kTagAssign = 2;
// How long rank 0's main thread sleeps when no request is waiting: short against a run
// (tens of milliseconds), long enough not to take a core from rank 0's own workers.
constexpr auto kPollInterval = std::chrono::microseconds(500);

void Check(int status, const char* what) {
  if (status != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

// A worker process: asks for runs until told to stop.
void Work(const Campaign& campaign) {
  const YamlFileCache::Scope cached(campaign.cache());
  std::string message = "N";
  for (;;) {
    Check(MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, kTagRequest, MPI_COMM_WORLD),
          "MPI_Send");
    std::int64_t run = -1;
    Check(MPI_Recv(&run, 1, MPI_INT64_T, 0, kTagAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    if (run < 0) return;
    try {
      message = "R" + RunsCsvRow(campaign, FlyRun(campaign, run));
    } catch (const std::exception& e) {
      message = std::string("E") + e.what();
    }
  }
}

}  // namespace

MpiSession::MpiSession() {
  int provided = 0;
  Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error("MPI: the library does not support threads (MPI_THREAD_FUNNELED)");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

int MpiSession::WorstCode(int code) const {
  int worst = 0;
  Check(MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
  return worst;
}

std::uint64_t MpiSession::Broadcast(std::uint64_t value) const {
  Check(MPI_Bcast(&value, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return value;
}

void FlyRunsMpi(const MpiSession& session, const Campaign& campaign, const std::vector<std::int64_t>& runs, int jobs,
                const std::function<void(const RunRecord&)>& on_done) {
  if (session.rank() != 0) return Work(campaign);
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex lock;
  std::exception_ptr first_error;
  auto fail = [&](std::exception_ptr error) {  // with `lock` held
    if (!first_error) first_error = error;
    stop = true;
  };
  // Rank 0's own workers.
  auto worker = [&] {
    const YamlFileCache::Scope cached(campaign.cache());
    for (size_t i = next++; i < runs.size() && !stop; i = next++) {
      try {
        const RunRecord record = FlyRun(campaign, runs[i]);
        const std::lock_guard<std::mutex> guard(lock);
        if (!stop) on_done(record);
      } catch (...) {
        const std::lock_guard<std::mutex> guard(lock);
        fail(std::current_exception());
      }
    }
  };
  // `jobs` copies of the worker loop (ParallelFor's threads), beside the main thread.
  std::thread local([&] { ParallelFor(JobThreads(jobs, kMaxJobs), jobs, [&](int) { worker(); }); });
  // The main thread serves the other ranks until each has been told to stop.
  for (int active = session.size() - 1; active > 0;) {
    int waiting = 0;
    MPI_Status status;
    Check(MPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &waiting, &status), "MPI_Iprobe");
    if (!waiting) {
      std::this_thread::sleep_for(kPollInterval);
      continue;
    }
    int length = 0;
    MPI_Get_count(&status, MPI_CHAR, &length);
    std::string message(static_cast<size_t>(length), '\0');
    Check(MPI_Recv(message.data(), length, MPI_CHAR, status.MPI_SOURCE, kTagRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "MPI_Recv");
    try {
      if (message.empty() || (message[0] != 'N' && message[0] != 'R' && message[0] != 'E')) {
        throw std::runtime_error("MPI: rank " + std::to_string(status.MPI_SOURCE) + " sent a malformed message");
      }
      if (message[0] == 'E') throw InputError("rank " + std::to_string(status.MPI_SOURCE) + ": " + message.substr(1));
      if (message[0] == 'R') {
        const RunRecord record =
            ParseRunsCsvRow(campaign, message.substr(1), "rank " + std::to_string(status.MPI_SOURCE));
        const std::lock_guard<std::mutex> guard(lock);
        if (!stop) on_done(record);
      }
    } catch (...) {
      const std::lock_guard<std::mutex> guard(lock);
      fail(std::current_exception());
    }
    const size_t i = stop ? runs.size() : next++;
    const std::int64_t run = i < runs.size() ? runs[i] : -1;
    if (run < 0) --active;
    Check(MPI_Send(&run, 1, MPI_INT64_T, status.MPI_SOURCE, kTagAssign, MPI_COMM_WORLD), "MPI_Send");
  }
  local.join();
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace heli
