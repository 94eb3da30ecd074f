#pragma once
// What `sphv list TOPIC` can list. Each topic registers itself, so a new
// topic is one new file, e.g. cmd_list_solvers.cpp:
//
//   #include "cli/list_topics.hpp"
//   namespace {
//   const sphv::cli::ListTopicRegistration reg{
//       "solvers", "linear solvers of the projection",
//       [](std::ostream& out) { out << "cgnr  conjugate gradients on the normal equations\n"; }};
//   }
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace sphv::cli {

struct ListTopic {
  std::string name, description;
  std::function<void(std::ostream&)> print;
};

/// Every registered topic, in registration order (cmd_list sorts by name).
std::vector<ListTopic>& list_topics();

struct ListTopicRegistration {
  ListTopicRegistration(std::string name, std::string description,
                        std::function<void(std::ostream&)> print) {
    list_topics().push_back({std::move(name), std::move(description), std::move(print)});
  }
};

}  // namespace sphv::cli
