// tracker/proposal_worker.h — one long-lived worker thread for the second proposal (§6): the
// tracker hands it one job per frame and waits once, so the optimisers never block on each
// other per energy evaluation.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace hotrack::internal {

class ProposalWorker {
 public:
  ProposalWorker();
  ~ProposalWorker();
  ProposalWorker(const ProposalWorker&) = delete;
  ProposalWorker& operator=(const ProposalWorker&) = delete;

  /// Starts `job` on the worker. Precondition: the previous job was waited for.
  /// The function object is stored by reference: keep it alive until wait() returns.
  void start(const std::function<void()>& job);
  /// Blocks until the job given to start() has finished.
  void wait();

 private:
  void loop();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void()>* job_ = nullptr;
  bool busy_ = false;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace hotrack::internal
