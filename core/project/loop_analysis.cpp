#include "project/loop_analysis.hpp"

#include "common/option_check.hpp"

#include "common/demand.hpp"
#include "common/limits.hpp"
#include "common/parse_number.hpp"
#include "common/text.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <exception>
#include <functional>
#include <future>
#include <list>
#include <thread>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "analysis/frequency_response.hpp"
#include "common/json.hpp"

namespace maxq {

namespace {

std::string fmt(double v, int prec = 4) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream os;
  os << std::fixed << std::setprecision(prec) << v;
  return os.str();
}

std::vector<int> signalIndices(const std::vector<Signal>& list,
                               const std::vector<std::string>& names,
                               const std::string& systemTitle, const char* what,
                               const SourceLocation& where) {
  std::vector<int> idx;
  for (const auto& n : names) {
    int k = findSignal(list, n);
    if (k < 0) {
      std::string known;
      for (size_t i = 0; i < list.size() && i < 60; ++i) known += (i ? ", " : "") + list[i].name;
      throw MaxqError("system '" + systemTitle + "' has no " + what + " named '" + n +
                          "' (it has: " + known + ")",
                      where);
    }
    idx.push_back(k);
  }
  return idx;
}

// Runs the tasks on `threads` workers (0 = hardware concurrency), each task once; the first
// exception (in task order) is rethrown after all have finished.
void runTasks(const std::vector<std::function<void()>>& tasks, int threads) {
  std::vector<std::exception_ptr> errors(tasks.size());
  const size_t workers = std::min(
      tasks.size(), static_cast<size_t>(
                        threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency())));
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t k = next++; k < tasks.size(); k = next++) {
      try {
        tasks[k]();
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (size_t t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace

std::vector<FlexModePole> flexModePoles(const StateSpace& G) {
  std::vector<FlexModePole> out;
  auto baseName = [](const std::string& n) {
    const auto dot = n.rfind('.');
    return dot == std::string::npos ? n : n.substr(dot + 1);
  };
  std::vector<std::pair<std::string, int>> rates;  // (eta name, etadot state index)
  for (int i = 0; i < G.nstates(); ++i) {
    const std::string n = baseName(G.states[i].name);
    if (n.rfind("eta_", 0) != 0) continue;
    for (int k = 0; k < G.nstates(); ++k)
      if (baseName(G.states[k].name) == "etadot_" + n.substr(4)) rates.push_back({n, k});
  }
  if (rates.empty()) return out;
  Eigen::EigenSolver<Eigen::MatrixXd> es(G.A, true);
  const Eigen::VectorXcd ev = es.eigenvalues();
  const Eigen::MatrixXcd V = es.eigenvectors();
  for (const auto& [name, k] : rates) {
    int best = -1;
    double bestW = 0.0;
    for (int j = 0; j < ev.size(); ++j) {
      if (ev(j).imag() <= 0.0) continue;
      const double c = std::abs(V(k, j)) / V.col(j).norm();
      if (best < 0 || c > bestW) best = j, bestW = c;
    }
    if (best < 0) continue;
    FlexModePole p;
    p.mode = name;
    p.w = std::abs(ev(best));
    p.zeta = -ev(best).real() / p.w;
    out.push_back(p);
  }
  return out;
}

std::vector<FlexPeak> findFlexPeaks(const std::vector<FlexModePole>& modes, const BodeData& b) {
  std::vector<FlexPeak> out;
  const int n = static_cast<int>(b.w.size());
  for (const FlexModePole& m : modes) {
    if (n < 3 || m.w < b.w.front() || m.w > b.w.back()) continue;  // outside the analysed range
    FlexPeak p;
    p.mode = m.mode;
    p.modeW = m.w;
    p.modeZeta = m.zeta;
    int best = -1, nearest = 0;
    for (int k = 0; k < n; ++k) {
      if (std::abs(b.w[k] - m.w) < std::abs(b.w[nearest] - m.w)) nearest = k;
      if (k == 0 || k == n - 1 || b.w[k] < 0.9 * m.w || b.w[k] > 1.1 * m.w) continue;
      if (b.magDb[k] > b.magDb[k - 1] && b.magDb[k] >= b.magDb[k + 1] &&
          (best < 0 || std::abs(b.w[k] - m.w) < std::abs(b.w[best] - m.w)))
        best = k;
    }
    p.resonant = best >= 0;
    if (best < 0) best = nearest;
    p.w = b.w[best];
    p.magDb = b.magDb[best];
    double ph = std::fmod(b.phaseDeg[best], 360.0);
    if (ph > 0) ph -= 360.0;
    p.phaseDeg = ph;
    double d = std::fmod(ph + 180.0, 360.0);
    if (d > 180.0) d -= 360.0;
    if (d <= -180.0) d += 360.0;
    p.phaseFrom180 = d;
    p.gainStabilized = p.magDb < -6.0;
    out.push_back(p);
  }
  std::sort(out.begin(), out.end(),
            [](const FlexPeak& a, const FlexPeak& c) { return a.modeW < c.modeW; });
  return out;
}

void LoopAnalysisSpec::validate() const {
  MAXQ_CHECK_OPTION_AT(!openLoopTitle.empty(), LoopAnalysisSpec, openLoopTitle,
                       "must name an open-loop system", where);
  try {
    grid.validate();
  } catch (const MaxqError& e) {
    throw MaxqError(e.message(), whereGrid.known() ? whereGrid : where);
  }
  MAXQ_CHECK_OPTION_AT(!loopNames.empty(), LoopAnalysisSpec, loopNames,
                       "must name at least one loop", where);
  MAXQ_CHECK_OPTION_AT(sigmas.empty() || !closedLoopTitle.empty(), LoopAnalysisSpec,
                       closedLoopTitle, "singular values need a closed-loop system", where);
}

bool parseLoopAnalysisSpec(const Dataset& ds, LoopAnalysisSpec& spec, Diagnostics& diag) {
  const int before = diag.errorCount();
  DatasetReader rd(ds, diag);
  spec = LoopAnalysisSpec{};
  spec.title = ds.title;
  spec.where = ds.where;
  spec.configuration = ds.title;
  for (const InpLine* l : ds.dataLines()) {
    const SourceLocation at = ds.at(*l);
    const std::string& label = l->label;
    if (!l->hasColon) {
      diag.error(at, "expected 'label : value' (e.g. 'Open-Loop System : <title>'), found '" +
                         l->text + "'");
    } else if (startsWithIgnoreCase(label, "Configuration")) {
      rd.text(*l, spec.configuration, "a configuration name");
    } else if (startsWithIgnoreCase(label, "Open-Loop System") ||
               startsWithIgnoreCase(label, "Open Loop System")) {
      rd.text(*l, spec.openLoopTitle, "the open-loop system title");
      spec.whereOpenLoop = at;
    } else if (startsWithIgnoreCase(label, "Closed-Loop System") ||
               startsWithIgnoreCase(label, "Closed Loop System")) {
      rd.text(*l, spec.closedLoopTitle, "the closed-loop system title");
      spec.whereClosedLoop = at;
    } else if (startsWithIgnoreCase(label, "Loop Closure")) {
      std::string w;
      if (rd.word(*l, 0, {"Positive", "Negative"}, w, "the loop closure"))
        spec.positiveClosure = equalsIgnoreCase(w, "Positive");
    } else if (startsWithIgnoreCase(label, "Loop Names")) {
      if (l->values.empty())
        diag.error(at, "expected the loop names after ':' (e.g. Roll Pitch Yaw)");
      else
        spec.loopNames = l->values;
    } else if (startsWithIgnoreCase(label, "Singular Values")) {
      SigmaSpec s;
      s.where = at;
      auto comma = label.find(',');
      s.name = trimCopy(comma == std::string::npos ? label : label.substr(comma + 1));
      int mode = 0;
      for (const auto& v : l->values) {
        if (equalsIgnoreCase(v, "inputs"))
          mode = 1;
        else if (equalsIgnoreCase(v, "outputs"))
          mode = 2;
        else if (mode == 1)
          s.inputs.push_back(v);
        else if (mode == 2)
          s.outputs.push_back(v);
        else
          mode = -1;
      }
      if (mode < 0 || s.inputs.empty() || s.outputs.empty())
        diag.error(at, "expected 'inputs <names> outputs <names>' after ':', found '" +
                           l->valueText + "'");
      else
        spec.sigmas.push_back(s);
    } else if (startsWithIgnoreCase(label, "Frequency Range")) {
      std::vector<double> v;
      spec.whereGrid = at;
      if (rd.numbers(*l, 3, v, "Wmin Wmax (rad/s) and the number of points")) {
        spec.grid.wmin = v[0];
        spec.grid.wmax = v[1];
        long long points = 0;
        if (!(v[0] > 0) || !(v[1] > v[0]))
          diag.error(at, "the frequency range needs 0 < Wmin < Wmax");
        if (!wholeNumberInRange(v[2], 2, limits::kMaxFrequencyPoints, points))
          diag.error(
              at,
              "the number of points must be an integer between 2 and 1e7 (docs/limits.md), found " +
                  quoteForMessage(l->values[2]));
        else
          spec.grid.points = static_cast<int>(points);
      }
    } else {
      diag.error(
          at,
          "unknown line '" + label +
              "' in a FREQUENCY CONTROL ANALYSIS dataset (expected Configuration Name, "
              "Open-Loop System, Loop Closure, Loop Names, Closed-Loop System, Singular Values, Frequency Range)");
    }
  }
  if (spec.openLoopTitle.empty())
    diag.error(ds.where, "dataset '" + ds.title + "' has no 'Open-Loop System : <title>' line");
  if (!spec.sigmas.empty() && spec.closedLoopTitle.empty())
    diag.error(spec.sigmas.front().where,
               "singular values need a 'Closed-Loop System : <title>' line");
  return diag.errorCount() == before;
}

LoopAnalysisResult analyzeLoops(const QdrFile& qdr, const LoopAnalysisSpec& spec) {
  return analyzeLoops(qdr, spec, LoopAnalysisOptions{});
}

namespace {
// "L = G (...); Pitch loop opened, Roll and Yaw closed (negative feedback)": what loop i of the
// spec's loops is, for the report (both paths below).
std::string loopDescription(const LoopAnalysisSpec& spec, const std::string& base, int i) {
  std::string d = base + spec.loopNames[i] + " loop opened";
  if (spec.loopNames.size() > 1) {
    d += ", ";
    for (size_t k = 0, c = 0; k < spec.loopNames.size(); ++k)
      if (static_cast<int>(k) != i) d += (c++ ? " and " : "") + spec.loopNames[k];
    d += " closed (negative feedback)";
  }
  return d;
}

// The per-piece path (LoopAnalysisOptions::shareReductions = false): each piece with its own
// reduction, sequentially.
LoopAnalysisResult analyzeLoopsPerPiece(const QdrFile& qdr, const LoopAnalysisSpec& spec,
                                        const LoopAnalysisOptions& options, const StateSpace& G,
                                        const StateSpace& L, const std::string& base,
                                        const MarginOptions& mo, LoopAnalysisResult r) {
  const int M = static_cast<int>(spec.loopNames.size());
  const std::vector<FlexModePole> flexModes = flexModePoles(G);
  for (int i = 0; i < M; ++i) {
    if (options.progress && !options.progress(static_cast<double>(i) / M,
                                              spec.loopNames[i] + " loop of " + spec.configuration))
      throw MaxqError("Frequency Control Analysis of '" + spec.configuration +
                          "' cancelled before the " + spec.loopNames[i] + " loop (" +
                          std::to_string(i) + " of " + std::to_string(M) + " loops done)",
                      spec.where);
    LoopTransfer li = M == 1 ? LoopTransfer{L, 0, {}, "single loop"} : loopAtATime(L, i);
    AxisAnalysis ax;
    ax.name = spec.loopNames[i];
    ax.description = loopDescription(spec, base, i);
    if (options.bode) ax.bode = bode(li.L, 0, 0, r.w);
    ax.margins = margins(li.L, mo);
    ax.flexPeaks = findFlexPeaks(flexModes, ax.bode);
    r.axes.push_back(std::move(ax));
  }
  if (!spec.closedLoopTitle.empty()) {
    const StateSpace* T = qdr.findSystem(spec.closedLoopTitle);
    if (!T)
      throw MaxqError(
          "closed-loop system '" + spec.closedLoopTitle + "' is not in the systems file",
          spec.whereClosedLoop);
    r.closedLoopStates = T->nstates();
    if (T->nstates() > 0) {
      Eigen::VectorXcd ev = T->A.eigenvalues();
      r.closedLoopMaxRealPole = ev.real().maxCoeff();
      r.closedLoopStable = r.closedLoopMaxRealPole < 0;
    } else {
      r.closedLoopStable = true;
      r.closedLoopMaxRealPole = -INFINITY;
    }
    for (const auto& s : spec.sigmas) {
      if (!options.sigmas) break;
      std::vector<int> in = signalIndices(T->inputs, s.inputs, T->title, "input", s.where);
      std::vector<int> out = signalIndices(T->outputs, s.outputs, T->title, "output", s.where);
      StateSpace sub = selectOutputs(selectInputs(*T, in), out);
      SigmaAnalysis sa;
      sa.name = s.name;
      sa.inputs = s.inputs;
      sa.outputs = s.outputs;
      sa.sigma = sigma(sub, r.w);
      r.sigmas.push_back(std::move(sa));
    }
  }
  return r;
}
}  // namespace

LoopAnalysisResult analyzeLoops(const QdrFile& qdr, const LoopAnalysisSpec& spec,
                                const LoopAnalysisOptions& options) {
  spec.validate();
  LoopAnalysisResult r;
  r.spec = spec;
  const StateSpace* G = qdr.findSystem(spec.openLoopTitle);
  if (!G)
    throw MaxqError("open-loop system '" + spec.openLoopTitle + "' is not in the systems file",
                    spec.whereOpenLoop);
  const int M = static_cast<int>(spec.loopNames.size());
  if (G->ninputs() < M || G->noutputs() < M)
    throw MaxqError("open-loop system '" + G->title + "' has " + std::to_string(G->ninputs()) +
                        " inputs and " + std::to_string(G->noutputs()) + " outputs, but " +
                        std::to_string(M) + " loops are named (the loops are its first " +
                        std::to_string(M) + " inputs and outputs)",
                    spec.whereOpenLoop);
  r.openLoopStates = G->nstates();
  // The loops are the first M inputs and outputs; further inputs (commands, gust) and outputs
  // (sensors) of the open-loop system do not take part.
  std::vector<int> first(M);
  for (int k = 0; k < M; ++k) first[k] = k;
  const StateSpace Gloop = selectOutputs(selectInputs(*G, first), first);
  r.w = spec.grid.frequencies();

  StateSpace L = Gloop;
  std::string base;
  if (spec.positiveClosure) {
    LoopTransfer lt = loopFromOpenLoopSystem(Gloop);
    L = lt.L;
    base = "L = -G (the physical loop closes with u = +y); ";
  } else {
    base = "L = G (negative-feedback closure); ";
  }
  MarginOptions mo;
  mo.grid = r.w;
  mo.freq = options.freq;
  // Progress per loop (and cancel between loops) needs the loops one after the other: the
  // per-piece path, which gives the same numbers (to 1e-10; tests/example/test_flex_example).
  if (!options.shareReductions || options.progress)
    return analyzeLoopsPerPiece(qdr, spec, options, *G, L, base, mo, std::move(r));

  // The O(n^3) work is shared wherever the matrices are the same, and the independent pieces run
  // in parallel (results do not depend on the thread count):
  //  * per loop, ONE reduction of A_i (FrequencyEvaluator) serves its Bode data and its margins
  //    (the Bode pass uses the default engine options; when options.freq asks for another engine
  //    the two keep separate reductions, as before);
  //  * every loop-at-a-time transfer closes (negative unity feedback of its open loop) to the same
  //    all-loops-closed matrix A - B (I + D)^-1 C of L, so its eigenvalues are computed once and
  //    handed to every loop's margins;
  //  * the closed-loop eigenvalues come from the first singular-value set's reduction (the same
  //    closed-loop A) instead of a separate eigenvalue problem.
  // A_i itself differs from loop to loop (A - B E_i C), so each loop keeps its own reduction.
  // The pieces run on a pool of workers (below); the frequency passes inside a piece share the
  // rest of the machine: threads / pieces each (at least 1), so the process has about as many
  // busy threads as cores (nested pools of P workers x P grid threads oversubscribed P-fold).
  // Set just before the pool starts, when the number of pieces is known.
  int innerThreads = 1;
  FreqOptions bodeOptions;
  const bool shareBode = bodeOptions.method == options.freq.method &&
                         bodeOptions.balance == options.freq.balance &&
                         bodeOptions.blockCouplingBound == options.freq.blockCouplingBound &&
                         bodeOptions.refineCancellation == options.freq.refineCancellation &&
                         bodeOptions.cancellationRatio == options.freq.cancellationRatio &&
                         bodeOptions.normwiseCancellation == options.freq.normwiseCancellation;
  std::vector<FlexModePole> flexModes;
  Eigen::VectorXcd allClosedPoles;
  bool haveAllClosedPoles = false;
  std::vector<AxisAnalysis> axes(M);
  const StateSpace* T = nullptr;
  if (!spec.closedLoopTitle.empty()) {
    T = qdr.findSystem(spec.closedLoopTitle);
    if (!T)
      throw MaxqError(
          "closed-loop system '" + spec.closedLoopTitle + "' is not in the systems file",
          spec.whereClosedLoop);
  }
  // Signal lookups first (they throw at the dataset line), then the heavy work.
  std::vector<int> sigmaIn, sigmaOut;           // union of the sets' closed-loop inputs / outputs
  std::vector<std::vector<int>> setIn, setOut;  // each set's positions in the union
  if (T && options.sigmas) {
    auto position = [](std::vector<int>& list, int k) {
      for (size_t j = 0; j < list.size(); ++j)
        if (list[j] == k) return static_cast<int>(j);
      list.push_back(k);
      return static_cast<int>(list.size() - 1);
    };
    for (const auto& s : spec.sigmas) {
      std::vector<int> in = signalIndices(T->inputs, s.inputs, T->title, "input", s.where);
      std::vector<int> out = signalIndices(T->outputs, s.outputs, T->title, "output", s.where);
      setIn.emplace_back();
      setOut.emplace_back();
      for (int k : in) setIn.back().push_back(position(sigmaIn, k));
      for (int k : out) setOut.back().push_back(position(sigmaOut, k));
    }
  }
  Eigen::VectorXcd closedPolesT;
  std::vector<SigmaAnalysis> sigmas;

  // Tasks are taken in this order, so the all-loops-closed poles are being computed (or done)
  // before any loop task waits for them: no deadlock with any number of workers.
  std::vector<std::function<void()>> tasks;
  std::promise<void> polesPromise;
  const std::shared_future<void> polesReady = polesPromise.get_future().share();
  tasks.push_back([&] { flexModes = flexModePoles(*G); });
  tasks.push_back([&] {
    try {
      const int m = L.ninputs();
      Eigen::FullPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(m, m) + L.D);
      // not invertible: each loop's margins() computes (and judges) its own closure
      if (M > 1 && L.nstates() > 0 && lu.isInvertible()) {
        const Eigen::MatrixXd Acl = L.A - L.B * lu.solve(L.C);
        allClosedPoles = Eigen::EigenSolver<Eigen::MatrixXd>(Acl, false).eigenvalues();
        haveAllClosedPoles = true;
      }
    } catch (...) {
      haveAllClosedPoles = false;
    }
    polesPromise.set_value();
  });
  for (int i = 0; i < M; ++i) {
    tasks.push_back([&, i] {
      LoopTransfer li = M == 1 ? LoopTransfer{L, 0, {}, "single loop"} : loopAtATime(L, i);
      AxisAnalysis& ax = axes[i];
      ax.name = spec.loopNames[i];
      ax.description = loopDescription(spec, base, i);
      li.L.validate();
      FrequencyEvaluator ev(li.L, options.freq);
      if (options.bode)
        ax.bode = shareBode ? bode(ev, r.w, bodeOptions) : bode(li.L, 0, 0, r.w, bodeOptions);
      MarginOptions loopOptions = mo;  // the Bode pass already evaluated L on the margin grid
      if (options.bode && shareBode && ax.bode.response.size() == r.w.size())
        loopOptions.gridValues = &ax.bode.response;
      polesReady.wait();
      ax.margins = margins(li.L, ev, loopOptions, haveAllClosedPoles ? &allClosedPoles : nullptr);
    });
  }
  // One task per singular-value set, each with its own reduction of its channels (a union of
  // all sets' channels would re-solve a cancelling point for every channel, which costs more
  // than the reduction it saves); the first set's reduction also gives the closed-loop poles.
  sigmas.resize(spec.sigmas.size());
  if (T && T->nstates() > 0 && (setIn.empty()))
    tasks.push_back([&] { closedPolesT = T->A.eigenvalues(); });
  for (size_t k = 0; T && k < setIn.size(); ++k) {
    tasks.push_back([&, k] {
      std::vector<int> in, out;
      for (int j : setIn[k]) in.push_back(sigmaIn[j]);
      for (int j : setOut[k]) out.push_back(sigmaOut[j]);
      const StateSpace sub = selectOutputs(selectInputs(*T, in), out);
      FreqOptions sigmaOptions;  // singular values: cancellation judged against ||G||
      sigmaOptions.normwiseCancellation = true;
      sigmaOptions.threads = innerThreads;
      const FrequencyEvaluator ev(sub, sigmaOptions);
      if (k == 0 && T->nstates() > 0) closedPolesT = ev.poles();
      SigmaAnalysis& sa = sigmas[k];
      sa.name = spec.sigmas[k].name;
      sa.inputs = spec.sigmas[k].inputs;
      sa.outputs = spec.sigmas[k].outputs;
      sa.sigma = sigma(freqResponse(ev, r.w, sigmaOptions));
    });
  }
  const int poolWorkers = options.freq.threads == 1 ? 1 : 0;
  const int cores = options.freq.threads > 0
                        ? options.freq.threads
                        : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  innerThreads = std::max(1, cores / static_cast<int>(tasks.size()));
  bodeOptions.threads = innerThreads;
  mo.freq.threads = innerThreads;
  runTasks(tasks, poolWorkers);

  for (auto& ax : axes) {
    ax.flexPeaks = findFlexPeaks(flexModes, ax.bode);
    r.axes.push_back(std::move(ax));
  }
  if (T) {
    r.closedLoopStates = T->nstates();
    if (T->nstates() > 0) {
      r.closedLoopMaxRealPole = closedPolesT.real().maxCoeff();
      r.closedLoopStable = r.closedLoopMaxRealPole < 0;
    } else {
      r.closedLoopStable = true;
      r.closedLoopMaxRealPole = -INFINITY;
    }
    if (options.sigmas) r.sigmas = std::move(sigmas);
  }
  return r;
}

std::vector<LoopAnalysisResult> analyzeLoopsAll(const std::vector<LoopAnalysisJob>& jobs,
                                                const LoopAnalysisOptions& options) {
  for (const auto& j : jobs) MAXQ_DEMAND(j.qdr != nullptr);
  std::vector<LoopAnalysisResult> results(jobs.size());
  const double n = static_cast<double>(jobs.size());
  if (jobs.size() <= 1 || options.progress) {
    for (size_t c = 0; c < jobs.size(); ++c) {
      LoopAnalysisOptions o = options;
      if (options.progress)
        o.progress = [&options, c, n](double f, const std::string& what) {
          return options.progress((c + f) / n, what);
        };
      results[c] = analyzeLoops(*jobs[c].qdr, jobs[c].spec, o);
    }
    return results;
  }
  const int threads = options.freq.threads > 0
                          ? options.freq.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  LoopAnalysisOptions each = options;
  each.freq.threads = std::max(1, threads / static_cast<int>(jobs.size()));
  std::vector<std::function<void()>> tasks;
  for (size_t c = 0; c < jobs.size(); ++c)
    tasks.push_back([&, c] { results[c] = analyzeLoops(*jobs[c].qdr, jobs[c].spec, each); });
  runTasks(tasks, threads);
  return results;
}

std::vector<LoopAnalysisResult> analyzeConfigurations(const std::vector<LoopAnalysisCase>& cases,
                                                      const QdrFile& current,
                                                      const LoopAnalysisOptions& options) {
  std::list<std::pair<std::string, QdrFile>>
      loaded;  // each other systems file once (stable addresses)
  std::vector<LoopAnalysisJob> jobs;
  for (size_t c = 0; c < cases.size(); ++c) {
    const QdrFile* qdr = &current;
    if (!cases[c].qdrPath.empty()) {
      auto it = std::find_if(loaded.begin(), loaded.end(),
                             [&](const auto& p) { return p.first == cases[c].qdrPath; });
      if (it == loaded.end()) {
        Diagnostics d;
        QdrFile q = QdrFile::load(cases[c].qdrPath, d);
        if (d.hasErrors()) throw MaxqError(d.toString());
        loaded.emplace_back(cases[c].qdrPath, std::move(q));
        it = std::prev(loaded.end());
      }
      qdr = &it->second;
    }
    jobs.push_back({qdr, cases[c].spec});
  }
  std::vector<LoopAnalysisResult> results = analyzeLoopsAll(jobs, options);
  alignConfigurations(results);
  return results;
}

LoopAnalysisSpec openLoopSpec(const std::string& openLoopTitle, const std::string& configuration) {
  LoopAnalysisSpec s;
  s.title = configuration;
  s.configuration = configuration;
  s.openLoopTitle = openLoopTitle;
  return s;
}

std::string openLoopPairingProblem(const StateSpace& g, int loops) {
  if (g.ninputs() < loops || g.noutputs() < loops)
    return "'" + g.title + "' has " + std::to_string(g.ninputs()) + " inputs and " +
           std::to_string(g.noutputs()) + " outputs; an open loop of " + std::to_string(loops) +
           " loops needs at least " + std::to_string(loops) + " of each";
  for (int k = 0; k < loops; ++k) {
    const Signal& in = g.inputs[static_cast<size_t>(k)];
    const Signal& out = g.outputs[static_cast<size_t>(k)];
    if (!in.unit.empty() && !out.unit.empty() && in.unit != out.unit)
      return "input " + std::to_string(k + 1) + " '" + in.label() + "' and output " +
             std::to_string(k + 1) + " '" + out.label() + "' of '" + g.title +
             "' do not pair up (different units): it does not look like a loop cut open at one interface";
  }
  return {};
}

void alignConfigurations(std::vector<LoopAnalysisResult>& results) {
  if (results.size() < 2) return;
  const size_t M = results.front().axes.size();
  for (size_t i = 0; i < M; ++i) {
    std::vector<BodeData*> curves;
    for (auto& r : results)
      if (i < r.axes.size()) curves.push_back(&r.axes[i].bode);
    alignPhaseBranches(curves);
  }
}

std::string slugify(const std::string& text) {
  std::string s;
  for (unsigned char c : text) {
    if (std::isalnum(c))
      s += static_cast<char>(std::tolower(c));
    else if (!s.empty() && s.back() != '_')
      s += '_';
  }
  while (!s.empty() && s.back() == '_') s.pop_back();
  return s.empty() ? "config" : s;
}

namespace {
void writeMargins(JsonWriter& j, const MarginReport& m) {
  j.key("gain_margins").beginArray();
  for (const auto& g : m.gainMargins)
    j.beginObject().key("w").value(g.w).key("db").value(g.db).endObject();
  j.endArray();
  j.key("phase_margins").beginArray();
  for (const auto& p : m.phaseMargins)
    j.beginObject().key("w").value(p.w).key("deg").value(p.deg).endObject();
  j.endArray();
  j.key("delay_margins").beginArray();
  for (const auto& d : m.delayMargins)
    j.beginObject().key("w").value(d.w).key("s").value(d.s).endObject();
  j.endArray();
  auto lower = m.lowerGm(), upper = m.upperGm();
  j.key("gm_db");
  if (m.gm)
    j.value(m.gm->db);
  else
    j.null();
  j.key("gm_w");
  if (m.gm)
    j.value(m.gm->w);
  else
    j.null();
  j.key("pm_deg");
  if (m.pm)
    j.value(m.pm->deg);
  else
    j.null();
  j.key("pm_w");
  if (m.pm)
    j.value(m.pm->w);
  else
    j.null();
  j.key("lower_gm_db");
  if (lower)
    j.value(lower->db);
  else
    j.null();
  j.key("upper_gm_db");
  if (upper)
    j.value(upper->db);
  else
    j.null();
  j.key("stable").value(m.stable);
  j.key("dc_gain_infinite").value(m.dc.infinite);  // a free integrator: no crossing at w = 0
  j.key("dc_rule").value(m.dc.rule);
  j.key("notes").beginArray();
  for (const auto& n : m.notes) j.value(n);
  j.endArray();
}

// The smallest positive phase margin magnitude and the smallest gain-margin magnitude: the
// numbers a reviewer checks against the 6 dB / 30 deg requirement.
double worstPm(const MarginReport& m) {
  double v = INFINITY;
  for (const auto& p : m.phaseMargins) v = std::min(v, std::abs(p.deg));
  return v;
}
double worstGm(const MarginReport& m) {
  double v = INFINITY;
  for (const auto& g : m.gainMargins) v = std::min(v, std::abs(g.db));
  return v;
}
}  // namespace

std::string loopAnalysisJson(const std::vector<LoopAnalysisResult>& results) {
  JsonWriter j;
  j.beginObject();
  j.key("convention")
      .value(
          "negative feedback; L = -G for an open-loop system closed by u = +y; "
          "loop-at-a-time: one loop opened, the others closed");
  j.key("configurations").beginArray();
  for (const auto& r : results) {
    j.beginObject();
    j.key("name").value(r.spec.configuration);
    j.key("dataset").value(r.spec.title);
    j.key("open_loop_system").value(r.spec.openLoopTitle);
    j.key("open_loop_states").value(r.openLoopStates);
    j.key("closed_loop_system").value(r.spec.closedLoopTitle);
    j.key("closed_loop_states").value(r.closedLoopStates);
    j.key("closed_loop_stable").value(r.closedLoopStable);
    j.key("closed_loop_max_real_pole").value(r.closedLoopMaxRealPole);
    j.key("grid")
        .beginObject()
        .key("wmin")
        .value(r.spec.grid.wmin)
        .key("wmax")
        .value(r.spec.grid.wmax)
        .key("points")
        .value(r.spec.grid.points)
        .endObject();
    j.key("axes").beginArray();
    for (const auto& a : r.axes) {
      j.beginObject();
      j.key("name").value(a.name);
      j.key("loops").value(a.description);
      writeMargins(j, a.margins);
      j.key("worst_gm_db").value(worstGm(a.margins));
      j.key("worst_pm_deg").value(worstPm(a.margins));
      j.key("flex_peaks").beginArray();
      for (const auto& p : a.flexPeaks)
        j.beginObject()
            .key("mode")
            .value(p.mode)
            .key("mode_w")
            .value(p.modeW)
            .key("mode_zeta")
            .value(p.modeZeta)
            .key("resonant")
            .value(p.resonant)
            .key("w")
            .value(p.w)
            .key("mag_db")
            .value(p.magDb)
            .key("phase_deg")
            .value(p.phaseDeg)
            .key("phase_from_180_deg")
            .value(p.phaseFrom180)
            .key("gain_stabilized")
            .value(p.gainStabilized)
            .endObject();
      j.endArray();
      j.endObject();
    }
    j.endArray();
    j.key("sigma").beginArray();
    for (const auto& s : r.sigmas) {
      j.beginObject();
      j.key("name").value(s.name);
      j.key("inputs").beginArray();
      for (const auto& n : s.inputs) j.value(n);
      j.endArray();
      j.key("outputs").beginArray();
      for (const auto& n : s.outputs) j.value(n);
      j.endArray();
      j.key("peak").value(s.sigma.peak);
      j.key("peak_db").value(20 * std::log10(s.sigma.peak));
      j.key("w_peak").value(s.sigma.wPeak);
      // -3 dB bandwidth of the largest singular value relative to its low-frequency value.
      double bw = NAN;
      if (s.sigma.sv.cols() > 0) {
        double ref = s.sigma.sv(0, 0);
        for (Eigen::Index k = 0; k < s.sigma.sv.cols(); ++k)
          if (s.sigma.sv(0, k) < ref / std::sqrt(2.0) && s.sigma.w[k] > s.sigma.wPeak) {
            bw = s.sigma.w[k];
            break;
          }
      }
      j.key("bandwidth_w").value(bw);
      j.endObject();
    }
    j.endArray();
    j.endObject();
  }
  j.endArray();
  j.endObject();
  return j.str() + "\n";
}

std::string loopAnalysisMarkdown(const std::vector<LoopAnalysisResult>& results) {
  std::ostringstream os;
  os << "# Frequency Control Analysis\n\n";
  os << "Loop-at-a-time margins at the FCS / mixing-logic interface: each axis with its loop opened "
        "and the other loops closed. Negative-feedback convention (L = -G where the physical loop "
        "closes with u = +y). Gain margins in dB (negative = gain-reduction margin, e.g. the w = 0 "
        "crossing of an aerodynamically unstable loop), phase margins in deg.\n\n";
  os << "| axis |";
  for (const auto& r : results) os << ' ' << r.spec.configuration << " |";
  os << "\n|---|";
  for (size_t i = 0; i < results.size(); ++i) os << "---|";
  os << '\n';
  if (results.empty()) return os.str();
  const size_t M = results.front().axes.size();
  auto cell = [&](const MarginReport& m) {
    std::ostringstream c;
    auto lo = m.lowerGm(), up = m.upperGm();
    c << "GM ";
    c << (lo ? fmt(lo->db, 1) + " dB @" + fmt(lo->w, 3) : std::string("none"));
    c << " / ";
    c << (up ? "+" + fmt(up->db, 1) + " dB @" + fmt(up->w, 2) : std::string("none"));
    c << "; PM ";
    if (m.pm)
      c << fmt(m.pm->deg, 1) << " deg @" << fmt(m.pm->w, 3);
    else
      c << "none";
    c << "; " << (m.stable ? "stable" : "UNSTABLE");
    return c.str();
  };
  for (size_t i = 0; i < M; ++i) {
    os << "| " << results.front().axes[i].name << " |";
    for (const auto& r : results)
      os << ' ' << (i < r.axes.size() ? cell(r.axes[i].margins) : "-") << " |";
    os << '\n';
  }
  os << "\n## All crossings\n";
  for (const auto& r : results) {
    os << "\n### " << r.spec.configuration << "\n\n";
    os << "Open loop '" << r.spec.openLoopTitle << "' (" << r.openLoopStates << " states)";
    if (!r.spec.closedLoopTitle.empty())
      os << "; closed loop '" << r.spec.closedLoopTitle << "' (" << r.closedLoopStates
         << " states): " << (r.closedLoopStable ? "stable" : "UNSTABLE")
         << ", max Re(pole) = " << fmt(r.closedLoopMaxRealPole, 5) << " 1/s";
    os << ".\n\n";
    for (const auto& a : r.axes) {
      os << "- **" << a.name << "** (" << a.description << "): gain margins";
      if (a.margins.gainMargins.empty()) os << " none";
      for (const auto& g : a.margins.gainMargins)
        os << ' ' << fmt(g.db, 2) << " dB @ " << fmt(g.w, 4) << " rad/s;";
      os << " phase margins";
      if (a.margins.phaseMargins.empty()) os << " none";
      for (const auto& p : a.margins.phaseMargins)
        os << ' ' << fmt(p.deg, 2) << " deg @ " << fmt(p.w, 4) << " rad/s;";
      os << " delay margins";
      if (a.margins.delayMargins.empty()) os << " none";
      for (const auto& d : a.margins.delayMargins) os << ' ' << fmt(d.s, 3) << " s;";
      if (a.margins.dc.infinite) os << " |L(0)| = inf (free integrator: no crossing at w = 0);";
      for (const auto& n : a.margins.notes) os << " note: " << n << ';';
      os << '\n';
    }
    for (const auto& s : r.sigmas)
      os << "- Singular values, " << s.name << ": peak " << fmt(s.sigma.peak, 4) << " ("
         << fmt(20 * std::log10(s.sigma.peak), 2) << " dB) at " << fmt(s.sigma.wPeak, 4)
         << " rad/s\n";
  }
  bool anyFlex = false;
  for (const auto& r : results)
    for (const auto& a : r.axes) anyFlex = anyFlex || !a.flexPeaks.empty();
  if (anyFlex) {
    os << "\n## Flex\n\nBending-mode peaks of each loop: the local maximum of |L| nearest to each mode's "
          "open-loop pole (the pole most concentrated on its eta state pair), within 0.9..1.1 of its frequency. Gain-stabilized: peak below -6 dB; "
          "otherwise the phase at the peak, and its distance from -180 deg, decide.\n";
    for (const auto& r : results) {
      os << "\n### " << r.spec.configuration
         << "\n\n| axis | mode | pole f (Hz) | zeta | peak f (Hz) | |L| (dB) | phase (deg) | from -180 (deg) | |\n"
         << "|---|---|---|---|---|---|---|---|---|\n";
      for (const auto& a : r.axes)
        for (const auto& p : a.flexPeaks)
          os << "| " << a.name << " | " << p.mode << " | " << fmt(p.modeW / (2 * M_PI), 3) << " | "
             << fmt(p.modeZeta, 4) << " | " << fmt(p.w / (2 * M_PI), 3)
             << (p.resonant ? "" : " (no peak)") << " | " << fmt(p.magDb, 1) << " | "
             << fmt(p.phaseDeg, 1) << " | " << fmt(p.phaseFrom180, 1) << " | "
             << (p.gainStabilized ? "gain-stabilized" : "NOT gain-stabilized") << " |\n";
    }
  }
  if (results.size() == 2) {
    os << "\n## Differences (" << results[1].spec.configuration << " minus "
       << results[0].spec.configuration << ")\n\n";
    for (size_t i = 0; i < M && i < results[1].axes.size(); ++i) {
      const auto& a = results[0].axes[i].margins;
      const auto& b = results[1].axes[i].margins;
      os << "- " << results[0].axes[i].name << ": ";
      if (a.pm && b.pm)
        os << "PM " << fmt(b.pm->deg - a.pm->deg, 2) << " deg, crossover "
           << fmt(b.pm->w - a.pm->w, 4) << " rad/s";
      auto ua = a.upperGm(), ub = b.upperGm();
      if (ua && ub) os << "; upper GM " << fmt(ub->db - ua->db, 2) << " dB";
      auto la = a.lowerGm(), lb = b.lowerGm();
      if (la && lb) os << "; lower GM " << fmt(lb->db - la->db, 2) << " dB";
      os << '\n';
    }
  }
  return os.str();
}

std::vector<std::string> writeLoopAnalysisCsv(const LoopAnalysisResult& r, const std::string& dir,
                                              Diagnostics& diag) {
  namespace fs = std::filesystem;
  std::vector<std::string> written;
  std::error_code ec;
  fs::create_directories(dir, ec);
  const std::string slug = slugify(r.spec.configuration);
  auto open = [&](const std::string& name, std::ofstream& out) {
    std::string p = (fs::path(dir) / name).string();
    out.open(p);
    if (!out) {
      diag.error({}, "cannot write " + p);
      return false;
    }
    out << std::setprecision(17);
    written.push_back(p);
    return true;
  };
  for (const auto& a : r.axes) {
    std::ofstream out;
    if (!open(slug + "_" + slugify(a.name) + "_loop.csv", out)) continue;
    out << "w_rad_s,re,im,mag_db,phase_deg\n";
    for (size_t k = 0; k < a.bode.w.size(); ++k)
      out << a.bode.w[k] << ',' << a.bode.response[k].real() << ',' << a.bode.response[k].imag()
          << ',' << a.bode.magDb[k] << ',' << a.bode.phaseDeg[k] << '\n';
  }
  for (const auto& s : r.sigmas) {
    std::ofstream out;
    if (!open(slug + "_sigma_" + slugify(s.name) + ".csv", out)) continue;
    out << "w_rad_s";
    for (Eigen::Index i = 0; i < s.sigma.sv.rows(); ++i) out << ",sv" << i + 1;
    out << '\n';
    for (size_t k = 0; k < s.sigma.w.size(); ++k) {
      out << s.sigma.w[k];
      for (Eigen::Index i = 0; i < s.sigma.sv.rows(); ++i)
        out << ',' << s.sigma.sv(i, static_cast<Eigen::Index>(k));
      out << '\n';
    }
  }
  return written;
}

std::vector<std::string> loopAnalysisLogLines(const LoopAnalysisResult& r) {
  std::vector<std::string> out;
  out.push_back("Frequency Control Analysis: " + r.spec.configuration);
  for (const auto& a : r.axes) {
    auto lo = a.margins.lowerGm(), up = a.margins.upperGm();
    out.push_back(
        "  " + a.name + ": lower GM " + (lo ? fmt(lo->db, 2) + " dB" : std::string("none")) +
        ", upper GM " + (up ? fmt(up->db, 2) + " dB" : std::string("none")) + ", PM " +
        (a.margins.pm ? fmt(a.margins.pm->deg, 2) + " deg at " + fmt(a.margins.pm->w, 3) + " rad/s"
                      : std::string("none")) +
        (a.margins.stable ? ", stable" : ", UNSTABLE"));
    if (!a.flexPeaks.empty()) {
      double worst = -INFINITY;
      std::string which;
      for (const auto& p : a.flexPeaks)
        if (p.magDb > worst)
          worst = p.magDb, which = p.mode + " at " + fmt(p.w / (2 * M_PI), 2) + " Hz";
      out.push_back("    flex: " + std::to_string(a.flexPeaks.size()) + " bending peaks, highest " +
                    fmt(worst, 1) + " dB (" + which + ")");
    }
  }
  if (!r.spec.closedLoopTitle.empty())
    out.push_back(std::string("  closed loop ") + (r.closedLoopStable ? "stable" : "UNSTABLE") +
                  ", max Re(pole) = " + fmt(r.closedLoopMaxRealPole, 5));
  return out;
}

bool processFrequencyAnalysisDataset(const Dataset& dataset, RunContext& ctx) {
  LoopAnalysisSpec spec;
  if (!parseLoopAnalysisSpec(dataset, spec, *ctx.diag)) return false;
  const LoopAnalysisResult r = analyzeLoops(*ctx.qdr, spec);
  for (const std::string& line : loopAnalysisLogLines(r)) ctx.logLine(line);
  return true;
}

}  // namespace maxq
