#pragma once

#include <string>
#include <vector>

namespace dtrrt::bench {

struct Row {
  std::string pair;
  std::size_t size_bytes = 0;
  double p50_us = 0, p90_us = 0, p99_us = 0, throughput_msgs_s = 0;
  int lost = 0;
};

void printTable(const std::vector<Row>& rows, bool shm);
std::string writeCsv(const std::string& path, const std::vector<Row>& rows);  // "" or an error

}  // namespace dtrrt::bench
