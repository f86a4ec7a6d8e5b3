#include "tracker/proposal_worker.h"

namespace hotrack::internal {

ProposalWorker::ProposalWorker() : thread_([this] { loop(); }) {}

ProposalWorker::~ProposalWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void ProposalWorker::start(const std::function<void()>& job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &job;
    busy_ = true;
  }
  wake_.notify_one();
}

void ProposalWorker::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return !busy_; });
}

void ProposalWorker::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || job_ != nullptr; });
    if (stop_) return;
    const std::function<void()>* job = job_;
    job_ = nullptr;
    lock.unlock();
    (*job)();
    lock.lock();
    busy_ = false;
    done_.notify_one();
  }
}

}  // namespace hotrack::internal
