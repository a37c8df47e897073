#include "tuner/ipopt_search.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>

#include "tuner/batch_evaluator.hpp"
#include "tuner/run_book.hpp"

namespace kurmet::tuner {
namespace {

constexpr double kNoBound = 2e19;  // Ipopt's default nlp_upper_bound_inf is 1e19

std::mutex& IpoptMutex() {
  static std::mutex m;
  return m;
}

// What the run knows at one point: its evaluation and, once asked for, its derivatives.
struct Point {
  std::vector<double> z;  // where Ipopt asked (x = ToX(z) is the key)
  Evaluation value;
  bool has_derivatives = false;
  std::vector<std::vector<double>> d_residuals;    // [j][i]: d r_i / d z_j
  std::vector<double> d_objective;                 // [j]
  std::vector<std::vector<double>> d_constraints;  // [k][j]
};

class IpoptRun final : public Ipopt::TNLP {
 public:
  IpoptRun(const Problem& problem, const OptimiserSettings& settings, const OptimiseHooks& hooks,
           std::unique_lock<std::mutex>& ipopt_lock)
      : book_(problem, settings, hooks),
        lo_(problem.lower()),
        hi_(problem.upper()),
        start_(problem.start()),
        n_(lo_.size()),
        m_(problem.constraint_names().size()),
        residuals_(problem.residual_count()),
        workers_(ResolveWorkers(settings.workers)),
        max_evaluations_(static_cast<std::size_t>(settings.max_evaluations)),
        difference_step_(problem.difference_step()),
        reserved_(residuals_ > 0 ? n_ : 0),
        ipopt_lock_(ipopt_lock) {}

  RunBook& book() { return book_; }
  const std::string& stop_reason() const { return stop_reason_; }
  const std::exception_ptr& error() const { return error_; }

  /// The residuals' Jacobian at x (an evaluated point, bit for bit) in x's units, if the run
  /// computed it there.
  std::vector<std::vector<double>> JacobianAt(const std::vector<double>& x) const {
    const auto found = points_.find(x);
    if (found == points_.end() || !found->second.has_derivatives || residuals_ == 0) return {};
    std::vector<std::vector<double>> jacobian = found->second.d_residuals;
    for (std::size_t j = 0; j < n_; ++j) {
      for (double& d : jacobian[j]) d /= hi_[j] - lo_[j];
    }
    return jacobian;
  }

  /// Computes the derivatives at x (an evaluated point) if the run has not, after Ipopt has
  /// stopped: within the evaluations the run kept for them. A cancel met there is the run's
  /// stop reason.
  void Differentiate(const std::vector<double>& x) {
    const auto found = points_.find(x);
    if (error_ || found == points_.end()) return;
    final_batch_ = true;
    const std::vector<double> z = found->second.z;
    try {
      Derivatives(z.data());
    } catch (const StopRequest& stop) {
      if (stop.reason == "cancelled") stop_reason_ = stop.reason;
    } catch (const FailedEvaluation&) {
    } catch (...) {
      error_ = std::current_exception();
    }
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = static_cast<Ipopt::Index>(n_);
    m = static_cast<Ipopt::Index>(m_);
    nnz_jac_g = static_cast<Ipopt::Index>(n_ * m_);
    nnz_h_lag = static_cast<Ipopt::Index>(n_ * (n_ + 1) / 2);
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index, Ipopt::Number* z_l, Ipopt::Number* z_u, Ipopt::Index,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (std::size_t j = 0; j < n_; ++j) {
      z_l[j] = 0;
      z_u[j] = 1;
    }
    for (std::size_t k = 0; k < m_; ++k) {
      g_l[k] = -kNoBound;
      g_u[k] = 0;
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* z, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    for (std::size_t j = 0; j < n_; ++j) z[j] = (start_[j] - lo_[j]) / (hi_[j] - lo_[j]);
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number& f) override {
    return Guarded([&] { f = ValueAt(z).objective; });
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Index, Ipopt::Number* g) override {
    return Guarded([&] {
      const Evaluation& e = ValueAt(z);
      for (std::size_t k = 0; k < m_; ++k) g[k] = e.constraints[k];
    });
  }

  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number* grad) override {
    return Guarded([&] {
      const Point& p = Derivatives(z);
      for (std::size_t j = 0; j < n_; ++j) grad[j] = p.d_objective[j];
    });
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      for (std::size_t k = 0; k < m_; ++k) {
        for (std::size_t j = 0; j < n_; ++j) {
          rows[k * n_ + j] = static_cast<Ipopt::Index>(k);
          cols[k * n_ + j] = static_cast<Ipopt::Index>(j);
        }
      }
      return true;
    }
    return Guarded([&] {
      const Point& p = Derivatives(z);
      for (std::size_t k = 0; k < m_; ++k) {
        for (std::size_t j = 0; j < n_; ++j) values[k * n_ + j] = p.d_constraints[k][j];
      }
    });
  }

  // The Gauss-Newton Hessian, (1/N) J^T J, lower triangle row by row.
  bool eval_h(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols,
              Ipopt::Number* values) override {
    if (values == nullptr) {
      std::size_t e = 0;
      for (std::size_t a = 0; a < n_; ++a) {
        for (std::size_t b = 0; b <= a; ++b, ++e) {
          rows[e] = static_cast<Ipopt::Index>(a);
          cols[e] = static_cast<Ipopt::Index>(b);
        }
      }
      return true;
    }
    return Guarded([&] {
      const Point& p = Derivatives(z);
      std::size_t e = 0;
      for (std::size_t a = 0; a < n_; ++a) {
        for (std::size_t b = 0; b <= a; ++b, ++e) {
          double sum = 0;
          for (std::size_t i = 0; i < residuals_; ++i)
            sum += p.d_residuals[a][i] * p.d_residuals[b][i];
          values[e] = obj_factor * sum / static_cast<double>(residuals_);
        }
      }
    });
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return stop_reason_.empty() && !error_;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number*,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {}

 private:
  // f(), false once it threw (kept: a StopRequest's reason, else the exception) or when the
  // evaluation it needed failed. Ipopt's C core must not see an exception.
  template <class F>
  bool Guarded(F f) {
    if (error_ || !stop_reason_.empty()) return false;
    try {
      f();
      return true;
    } catch (const StopRequest& stop) {
      stop_reason_ = stop.reason;
    } catch (const FailedEvaluation&) {
    } catch (...) {
      error_ = std::current_exception();
    }
    return false;
  }

  struct FailedEvaluation {};

  // Within the bounds whatever Ipopt asks (its bound_relax_factor is 0, but a problem must
  // never see a point outside them).
  std::vector<double> ToX(const std::vector<double>& z) const {
    std::vector<double> x(n_);
    for (std::size_t j = 0; j < n_; ++j)
      x[j] = std::clamp(lo_[j] + z[j] * (hi_[j] - lo_[j]), lo_[j], hi_[j]);
    return x;
  }

  // Runs the points (z) as one batch with Ipopt's lock released, returning their evaluations.
  std::vector<Evaluation> Run(const std::vector<std::vector<double>>& zs) {
    // A batch that does not fit in the evaluation budget is not begun (a derivative needs all
    // of it); a least-squares run keeps n evaluations for the Jacobian at its best point.
    if (book_.result().history.size() + zs.size() + (final_batch_ ? 0 : reserved_) >
        max_evaluations_) {
      throw StopRequest{"max evaluations"};
    }
    std::vector<std::vector<double>> xs;
    for (const std::vector<double>& z : zs) xs.push_back(ToX(z));
    ipopt_lock_.unlock();
    std::vector<Evaluation> out;
    try {
      for (const EvaluationRecord* r : book_.RunBatch(xs, workers_, final_batch_))
        out.push_back(r->evaluation);
    } catch (...) {
      ipopt_lock_.lock();
      throw;
    }
    ipopt_lock_.lock();
    return out;
  }

  Point& PointAt(const Ipopt::Number* z) {
    std::vector<double> at(z, z + n_);
    std::vector<double> key = ToX(at);
    auto found = points_.find(key);
    if (found == points_.end()) {
      Point p;
      p.value = std::move(Run({at}).front());
      p.z = std::move(at);
      found = points_.emplace(std::move(key), std::move(p)).first;
    }
    return found->second;
  }

  const Evaluation& ValueAt(const Ipopt::Number* z) {
    const Point& p = PointAt(z);
    if (!p.value.ok) throw FailedEvaluation{};
    return p.value;
  }

  const Point& Derivatives(const Ipopt::Number* z) {
    Point& p = PointAt(z);
    if (!p.value.ok) throw FailedEvaluation{};
    if (p.has_derivatives) return p;
    // Forward steps, then backward ones for the coordinates whose forward point failed or
    // lies outside the bounds.
    std::vector<double> step(n_, difference_step_);
    for (std::size_t j = 0; j < n_; ++j) {
      if (z[j] + step[j] > 1) step[j] = -step[j];
    }
    std::vector<Evaluation> moved(n_);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<std::vector<double>> zs;
      std::vector<std::size_t> which;
      for (std::size_t j = 0; j < n_; ++j) {
        if (pass == 1 && moved[j].ok) continue;
        if (pass == 1) step[j] = -step[j];
        std::vector<double> zj(z, z + n_);
        zj[j] += step[j];
        if (zj[j] < 0 || zj[j] > 1) continue;
        zs.push_back(std::move(zj));
        which.push_back(j);
      }
      if (zs.empty()) break;
      std::vector<Evaluation> values = Run(zs);
      for (std::size_t k = 0; k < which.size(); ++k) moved[which[k]] = std::move(values[k]);
    }
    for (const Evaluation& e : moved) {
      if (!e.ok) throw FailedEvaluation{};
    }
    p.d_objective.assign(n_, 0);
    p.d_constraints.assign(m_, std::vector<double>(n_, 0));
    p.d_residuals.assign(n_, std::vector<double>(residuals_, 0));
    const std::vector<double>& r0 = p.value.residuals;
    for (std::size_t j = 0; j < n_; ++j) {
      const Evaluation& e = moved[j];
      for (std::size_t k = 0; k < m_; ++k)
        p.d_constraints[k][j] = (e.constraints[k] - p.value.constraints[k]) / step[j];
      if (residuals_ == 0) {
        p.d_objective[j] = (e.objective - p.value.objective) / step[j];
        continue;
      }
      if (e.residuals.size() != residuals_ || r0.size() != residuals_) {
        throw std::runtime_error("the problem returned the wrong number of residuals");
      }
      // The gradient of half the mean square, (1/N) J^T r, consistent with the Hessian.
      double g = 0;
      for (std::size_t i = 0; i < residuals_; ++i) {
        p.d_residuals[j][i] = (e.residuals[i] - r0[i]) / step[j];
        g += r0[i] * p.d_residuals[j][i];
      }
      p.d_objective[j] = g / static_cast<double>(residuals_);
    }
    p.has_derivatives = true;
    return p;
  }

  RunBook book_;
  const std::vector<double> lo_, hi_, start_;
  const std::size_t n_, m_, residuals_;
  const int workers_;
  const std::size_t max_evaluations_;
  const double difference_step_;
  const std::size_t reserved_;  // evaluations kept for the Jacobian at the best point
  bool final_batch_ = false;    // that Jacobian's batch
  std::unique_lock<std::mutex>& ipopt_lock_;
  std::map<std::vector<double>, Point> points_;  // by x, bit for bit
  std::string stop_reason_;
  std::exception_ptr error_;
};

std::string Reason(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "converged";
    case Ipopt::Solved_To_Acceptable_Level:
      return "converged (acceptable level)";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "round-off limited";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "max iterations";
    case Ipopt::Infeasible_Problem_Detected:
      return "locally infeasible";
    case Ipopt::Diverging_Iterates:
      return "diverging iterates";
    case Ipopt::Restoration_Failed:
      return "restoration failed";
    case Ipopt::Invalid_Number_Detected:
      return "failed evaluations";
    default:
      return "Ipopt stopped (status " + std::to_string(static_cast<int>(status)) + ")";
  }
}

}  // namespace

bool IsIpoptAlgorithm(const std::string& name) {
  return name == "ipopt";
}

OptimiseResult OptimiseIpopt(const Problem& problem, const OptimiserSettings& settings,
                             const OptimiseHooks& hooks) {
  std::unique_lock lock(IpoptMutex());
  Ipopt::SmartPtr<IpoptRun> run = new IpoptRun(problem, settings, hooks, lock);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("max_iter", 3000);  // the evaluation budget ends it first
  app->Options()->SetNumericValue("tol", 1e-7);
  app->Options()->SetNumericValue("acceptable_tol", 1e-5);
  app->Options()->SetIntegerValue("acceptable_iter", 3);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);  // the bounds are the problem's
  app->Options()->SetStringValue("hessian_approximation",
                                 problem.residual_count() > 0 ? "exact" : "limited-memory");
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    throw std::runtime_error("Ipopt did not initialise");
  }
  const Ipopt::ApplicationReturnStatus status =
      app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(run)));
  app = nullptr;  // its MUMPS is freed here, within the lock
  lock.unlock();
  if (run->error()) std::rethrow_exception(run->error());
  std::string reason = run->stop_reason().empty() ? Reason(status) : run->stop_reason();
  std::vector<std::vector<double>> jacobian;
  if (problem.residual_count() > 0 && !run->book().result().history.empty()) {
    const std::vector<double> best = run->book().result().best.x;
    if (run->book().result().best.evaluation.ok) {
      // The derivatives at the best point, if Ipopt did not ask for them there, from the
      // evaluations kept for them.
      lock.lock();
      run->Differentiate(best);
      lock.unlock();
      if (run->error()) std::rethrow_exception(run->error());
      jacobian = run->JacobianAt(best);
    }
  }
  if (run->stop_reason() == "cancelled") reason = "cancelled";  // met in the final batch
  OptimiseResult result = run->book().TakeResult(std::move(reason));
  result.residual_jacobian = std::move(jacobian);
  return result;
}

}  // namespace kurmet::tuner
