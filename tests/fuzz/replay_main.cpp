// Stand-in for libFuzzer where clang is not used: feeds the target every file
// of the given corpus directories, then deterministic pseudo-random inputs and
// mutations of the seeds. A target reports a bug by aborting, as under libFuzzer.
#include <csignal>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {
std::uint64_t state = 0x5EED;
std::uint64_t next() {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
const std::vector<std::uint8_t>* current = nullptr;

// On abort, print the input that caused it (hex), so it can become a seed.
extern "C" void on_abort(int) {
  if (current != nullptr) {
    std::fprintf(stderr, "replay: target aborted on input of %zu bytes:", current->size());
    for (std::uint8_t b : *current) std::fprintf(stderr, " %02x", b);
    std::fprintf(stderr, "\n");
  }
  std::signal(SIGABRT, SIG_DFL);
  std::raise(SIGABRT);
}

void run(const std::vector<std::uint8_t>& input) {
  current = &input;
  LLVMFuzzerTestOneInput(input.data(), input.size());
  current = nullptr;
}
}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGABRT, on_abort);
  std::vector<std::vector<std::uint8_t>> seeds;
  for (int i = 1; i < argc; ++i) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(argv[i], ec)) {
      if (!entry.is_regular_file()) continue;
      std::ifstream in(entry.path(), std::ios::binary);
      seeds.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    if (ec) {
      std::fprintf(stderr, "replay: cannot read corpus %s: %s\n", argv[i], ec.message().c_str());
      return 1;
    }
  }
  for (const auto& s : seeds) run(s);
  constexpr int kRandom = 5000, kMutated = 20000;
  for (int k = 0; k < kRandom; ++k) {
    std::vector<std::uint8_t> in(next() % 160);
    // Half printable text (the candump reader's alphabet), half raw bytes.
    const bool text = k % 2 == 0;
    static constexpr char kAlphabet[] = "()0123456789.#RrTABCDEFabcdef can0_x\t";
    for (auto& b : in) b = text ? static_cast<std::uint8_t>(kAlphabet[next() % (sizeof kAlphabet - 1)]) : static_cast<std::uint8_t>(next());
    run(in);
  }
  for (int k = 0; k < kMutated && !seeds.empty(); ++k) {
    std::vector<std::uint8_t> in = seeds[next() % seeds.size()];
    const int edits = 1 + static_cast<int>(next() % 4);
    for (int e = 0; e < edits; ++e) {
      const auto op = next() % 4;
      if (op == 0 && !in.empty()) in[next() % in.size()] ^= static_cast<std::uint8_t>(1u << (next() % 8));
      if (op == 1 && !in.empty()) in.resize(next() % in.size());
      if (op == 2) in.insert(in.begin() + static_cast<std::ptrdiff_t>(in.empty() ? 0 : next() % in.size()), static_cast<std::uint8_t>(next()));
      if (op == 3 && !in.empty()) in[next() % in.size()] = static_cast<std::uint8_t>(next());
    }
    run(in);
  }
  std::printf("replay: %zu seed inputs, %d random, %d mutated: no crash\n", seeds.size(), kRandom,
              seeds.empty() ? 0 : kMutated);
  return 0;
}
