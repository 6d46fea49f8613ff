#include "fluid/linear_solver.hpp"

#include <dlfcn.h>
#include <malloc.h>

#include <Eigen/UmfPackSupport>

namespace gannet::fluid {

namespace {

/// OpenBLAS threads on 2 cores oversubscribe and spin (STACK.md); the PFEM systems are far too
/// small to gain from them, so BLAS runs on one thread when OpenBLAS is the BLAS in use.
void use_one_blas_thread() {
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
}

/// UMFPACK through Eigen; the symbolic analysis is reused across the Picard iterations of a step.
class UmfpackSolver final : public LinearSolver {
 public:
  UmfpackSolver() {
    use_one_blas_thread();
    // UMFPACK allocates and frees its large workspaces at every factorization; glibc would map
    // and unmap them from the kernel each time (a quarter of the CPU time, bench/RESULTS.md).
    // Keeping them in the heap makes a step 1.3 to 2.3 times faster.
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
  }
  bool analyze(const SparseMatrix& a) override {
    lu_.analyzePattern(a);
    return lu_.info() == Eigen::Success;
  }
  bool factorize(const SparseMatrix& a) override {
    lu_.factorize(a);
    return lu_.info() == Eigen::Success;
  }
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    x = lu_.solve(b);
    return lu_.info() == Eigen::Success;
  }
  std::string name() const override { return "umfpack"; }

 private:
  Eigen::UmfPackLU<SparseMatrix> lu_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::umfpack:
      return std::make_unique<UmfpackSolver>();
  }
  return nullptr;
}

}  // namespace gannet::fluid
