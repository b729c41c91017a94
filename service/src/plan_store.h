#pragma once
// The plans the server has made, by id, bounded: when full the least
// recently used plan (stored or fetched) is dropped. Thread-safe.

#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <unordered_map>

namespace vsplan::service {

class PlanStore {
 public:
  explicit PlanStore(std::size_t capacity);

  // Stores the plan body (JSON text, with its "id") under a fresh id, made
  // by `make_body(id)`; returns the id and the body (which a concurrent
  // insert into a full store may already have dropped from the store).
  template <class MakeBody>
  std::pair<std::string, std::shared_ptr<const std::string>> Insert(MakeBody make_body) {
    const std::string id = NewId();
    auto body = std::make_shared<const std::string>(make_body(id));
    Put(id, body);
    return {id, body};
  }
  std::shared_ptr<const std::string> Find(const std::string& id);
  std::size_t size() const;
  std::size_t capacity() const { return capacity_; }

 private:
  std::string NewId();
  void Put(const std::string& id, std::shared_ptr<const std::string> body);

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::mt19937_64 random_;
  std::list<std::string> recency_;  // most recent first
  struct Entry {
    std::shared_ptr<const std::string> body;
    std::list<std::string>::iterator position;
  };
  std::unordered_map<std::string, Entry> entries_;
};

}  // namespace vsplan::service
