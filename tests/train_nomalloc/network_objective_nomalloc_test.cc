// Built against libtrain compiled with EIGEN_RUNTIME_NO_MALLOC. Two independent proofs that the
// objective's hot paths allocate nothing once its workspace is sized:
//  1. Eigen::internal::set_is_malloc_allowed(false) around the calls: Eigen asserts on any heap
//     allocation. That assertion is compiled out when NDEBUG is set (Release builds), so
//  2. this executable also interposes glibc's malloc family and counts every heap allocation
//     (Eigen's, the standard library's, anybody's) made while the guard is active.
#include <atomic>
#include <cstddef>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "propsense/train/network_objective.h"

#if defined(__GLIBC__)
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void Count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* malloc(std::size_t size) {
  Count();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  Count();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  Count();
  return __libc_realloc(pointer, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** pointer, std::size_t alignment, std::size_t size) {
  Count();
  *pointer = __libc_memalign(alignment, size);
  return *pointer == nullptr ? 12 /* ENOMEM */ : 0;
}
}
constexpr bool kCountsAllocations = true;
#else
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace
constexpr bool kCountsAllocations = false;
#endif

namespace propsense::train {
namespace {

Matrix RandomMatrix(Eigen::Index rows, Eigen::Index cols, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Matrix m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    m.data()[i] = -1.0 + 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  }
  return m;
}

// Switches Eigen's allocation check off and counts heap allocations while alive.
class NoMalloc {
 public:
  NoMalloc() {
    g_allocations = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    g_counting = true;
  }
  ~NoMalloc() {
    g_counting = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
  NoMalloc(const NoMalloc&) = delete;
  NoMalloc& operator=(const NoMalloc&) = delete;
  long allocations() const { return g_allocations.load(); }
};

TEST(NetworkObjectiveNoMalloc, TheCounterReallyCatchesAnAllocation) {
  if (!kCountsAllocations) GTEST_SKIP() << "allocation counting needs glibc";
  long counted = 0;
  {
    NoMalloc guard;
    Eigen::internal::set_is_malloc_allowed(true);  // let Eigen allocate; the counter must see it
    std::vector<double> v(1000, 1.0);
    Matrix m(50, 50);
    m.setZero();
    counted = guard.allocations();
    v[0] = m(0, 0);
  }
  EXPECT_GE(counted, 2);
}

#ifndef NDEBUG
// With assertions compiled in (Debug builds), Eigen's own guard aborts on an allocation.
TEST(NetworkObjectiveNoMalloc, EigensGuardAbortsOnAnAllocationInDebugBuilds) {
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Matrix m(50, 50);
        m.setZero();
      },
      "");
}
#endif

TEST(NetworkObjectiveNoMalloc, EvaluateAndNormalEquationsAndSampleGradientsAllocateNothing) {
  const std::vector<std::vector<int>> depths = {{10}, {30}, {12, 7}, {8, 6, 5}};
  for (const std::vector<int>& hidden : depths) {
    for (bool shortcut : {false, true}) {
      for (double r : {0.0, 0.1}) {
        NetworkSpec spec;
        spec.num_inputs = 3;
        spec.hidden_sizes = hidden;
        spec.num_outputs = 2;
        spec.shortcut = shortcut;
        spec.output_activation = Activation::kLogistic;
        NetworkObjective objective(spec, RandomMatrix(3, 1001, 1), RandomMatrix(2, 1001, 2), r);
        Vector x;
        InitializeParameters(spec, {}, &x);
        Vector gradient(x.size());
        Vector jt_r(x.size());
        Matrix jt_j(x.size(), x.size());
        double cost = 0.0;
        double sum_squares = 0.0;
        bool ok = true;
        long allocations = -1;
        {
          NoMalloc guard;
          ok = ok && objective.Evaluate(x, &cost, &gradient);
          ok = ok && objective.Evaluate(x, &cost, nullptr);
          ok = ok && objective.EvaluateNormalEquations(x, &sum_squares, &jt_r, &jt_j);
          ok = ok && objective.EvaluateSample(x, 17, &cost, &gradient);
          ok = ok && objective.EvaluateSample(x, 1000, &cost, nullptr);
          allocations = guard.allocations();
        }
        if (kCountsAllocations) {
          EXPECT_EQ(allocations, 0) << spec.ToString();
        }
        EXPECT_TRUE(ok) << spec.ToString();
        EXPECT_GT(gradient.norm(), 0.0) << spec.ToString();
        EXPECT_GT(jt_j.trace(), 0.0) << spec.ToString();
      }
    }
  }
}

}  // namespace
}  // namespace propsense::train
