// firetrack-bench: Google Benchmark cases for the product's hot paths.
//
// By default each case is repeated and only the aggregates (mean, median,
// stddev, cv) are printed: these machines are shared and noisy, so quote
// medians, and ratios against the baseline cases measured in the same run.
// Any --benchmark_* flag given on the command line overrides the defaults.

#include <benchmark/benchmark.h>

#include <string>
#include <string_view>
#include <vector>

int main(int argc, char** argv) {
  std::vector<char*> arguments(argv, argv + argc);
  bool repetitions_given = false;
  for (int index = 1; index < argc; ++index) {
    if (std::string_view(argv[index]).starts_with("--benchmark_repetitions"))
      repetitions_given = true;
  }
  std::string repetitions = "--benchmark_repetitions=9";
  std::string aggregates = "--benchmark_report_aggregates_only=true";
  if (!repetitions_given) {
    arguments.insert(arguments.begin() + 1, aggregates.data());
    arguments.insert(arguments.begin() + 1, repetitions.data());
  }
  int count = static_cast<int>(arguments.size());
  benchmark::Initialize(&count, arguments.data());
  if (benchmark::ReportUnrecognizedArguments(count, arguments.data())) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
