// Pinocchio (C++) peer of pfaff's multibody algorithms: values and ns/call on a URDF tree.
//
//   bench <job.txt> values   # JSON: M, rnea, nle, g, frames, aba at every state of the job
//   bench <job.txt> time     # JSON: ns/call of crba, rnea, nle, gravity, fk, aba, aba_derivatives
//
// Compiled with -shared -fPIC, the same file is also a library for timing in one process
// with pfaff (examples/pinocchio_peer.rs `paired`): the extern "C" functions at the end load a
// job's tree and run `iters` calls of one algorithm, the loops of `time` below.
//
// Built and driven by bench/peers/pinocchio_cpp.py (which writes the job and compares the
// values with pfaff's examples/pinocchio_peer.rs, reading the same job). The job is
// whitespace-separated tokens:
//
//   urdf <path>
//   coords <n> <name>...        pfaff's coordinate order; each name is a 1-dof joint here
//   lock <m> (<name> <value>)... joints locked (pinocchio::buildReducedModel) at the value
//   frames <k> <link>...        the links whose placements are compared
//   timing <target_ms> <batches> <state>
//   states <s>                  then per state: q (n), v (n), a (n), tau (n)
//
// Every input and output vector is in pfaff's coordinate order: coordinate k is the joint
// named coords[k], at Pinocchio's idx_v of that joint. The URDF must give every remaining
// joint one coordinate (nq = nv: no continuous, planar or floating joints; the driver turns
// `continuous` into `revolute` with huge limits and writes the planar root as
// prismatic x -> prismatic y -> revolute z).
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pin = pinocchio;
using Vec = Eigen::VectorXd;

namespace {

struct State {
  Vec q, v, a, tau;
};

struct Job {
  std::string urdf;
  std::vector<std::string> coords;
  std::vector<std::pair<std::string, double>> locked;
  std::vector<std::string> frames;
  double target_ms = 20.0;
  int batches = 5;
  int timing_state = 0;
  std::vector<State> states;
};

[[noreturn]] void fail(const std::string& msg) { throw std::runtime_error(msg); }

std::string token(std::istream& in, const char* what) {
  std::string s;
  if (!(in >> s)) fail(std::string("job: expected ") + what);
  return s;
}

double number(std::istream& in, const char* what) {
  std::string s = token(in, what);
  try {
    size_t used = 0;
    double x = std::stod(s, &used);
    if (used != s.size()) fail("");
    return x;
  } catch (...) {
    fail(std::string("job: expected a number for ") + what + ", got '" + s + "'");
  }
}

void expect(std::istream& in, const char* key) {
  std::string s = token(in, key);
  if (s != key) fail(std::string("job: expected '") + key + "', got '" + s + "'");
}

Job read_job(const char* path) {
  std::ifstream in(path);
  if (!in) fail(std::string("cannot open job file ") + path);
  Job job;
  expect(in, "urdf");
  job.urdf = token(in, "urdf path");
  expect(in, "coords");
  int n = static_cast<int>(number(in, "coords count"));
  for (int i = 0; i < n; ++i) job.coords.push_back(token(in, "coordinate name"));
  expect(in, "lock");
  int m = static_cast<int>(number(in, "lock count"));
  for (int i = 0; i < m; ++i) {
    std::string name = token(in, "locked joint");
    job.locked.emplace_back(name, number(in, "locked value"));
  }
  expect(in, "frames");
  int k = static_cast<int>(number(in, "frames count"));
  for (int i = 0; i < k; ++i) job.frames.push_back(token(in, "frame name"));
  expect(in, "timing");
  job.target_ms = number(in, "target_ms");
  job.batches = static_cast<int>(number(in, "batches"));
  job.timing_state = static_cast<int>(number(in, "timing state"));
  expect(in, "states");
  int s = static_cast<int>(number(in, "states count"));
  for (int i = 0; i < s; ++i) {
    State st;
    for (Vec* x : {&st.q, &st.v, &st.a, &st.tau}) {
      x->resize(n);
      for (int j = 0; j < n; ++j) (*x)[j] = number(in, "state value");
    }
    job.states.push_back(st);
  }
  if (job.states.empty() || job.timing_state < 0 ||
      job.timing_state >= static_cast<int>(job.states.size()))
    fail("job: need at least one state and a valid timing state");
  return job;
}

// The reduced model: the URDF with the locked joints removed at their values.
pin::Model load_model(const Job& job) {
  pin::Model full;
  pin::urdf::buildModel(job.urdf, full);
  Vec q_ref = pin::neutral(full);
  std::vector<pin::JointIndex> lock;
  for (const auto& [name, value] : job.locked) {
    if (!full.existJointName(name)) fail("locked joint '" + name + "' not in the URDF");
    pin::JointIndex id = full.getJointId(name);
    if (full.joints[id].nq() != 1) fail("locked joint '" + name + "' has nq != 1");
    q_ref[full.joints[id].idx_q()] = value;
    lock.push_back(id);
  }
  pin::Model model = lock.empty() ? full : pin::buildReducedModel(full, lock, q_ref);
  if (model.nq != model.nv) fail("the tree has nq != nv (a continuous or multi-dof joint)");
  if (model.nv != static_cast<int>(job.coords.size()))
    fail("Pinocchio nv = " + std::to_string(model.nv) + ", the job has " +
         std::to_string(job.coords.size()) + " coordinates");
  return model;
}

// perm[k] = Pinocchio's index of pfaff's coordinate k.
std::vector<int> permutation(const pin::Model& model, const Job& job) {
  std::vector<int> perm;
  for (const auto& name : job.coords) {
    if (!model.existJointName(name)) fail("coordinate '" + name + "' is not a joint of the tree");
    const auto& j = model.joints[model.getJointId(name)];
    if (j.nv() != 1) fail("coordinate '" + name + "' has nv != 1");
    perm.push_back(j.idx_v());
  }
  return perm;
}

Vec to_pin(const Vec& x, const std::vector<int>& perm) {
  Vec y(x.size());
  for (size_t k = 0; k < perm.size(); ++k) y[perm[k]] = x[k];
  return y;
}

Vec to_pfaff(const Vec& y, const std::vector<int>& perm) {
  Vec x(y.size());
  for (size_t k = 0; k < perm.size(); ++k) x[k] = y[perm[k]];
  return x;
}

void print_vec(const char* key, const Vec& x) {
  std::printf("\"%s\": [", key);
  for (int i = 0; i < x.size(); ++i) std::printf("%s%.17g", i ? ", " : "", x[i]);
  std::printf("]");
}

// Fills the strictly lower triangle of the CRBA's upper-triangular result.
inline void symmetrize(Eigen::MatrixXd& m) {
  m.triangularView<Eigen::StrictlyLower>() = m.transpose().triangularView<Eigen::StrictlyLower>();
}

std::vector<pin::FrameIndex> frame_ids(const pin::Model& model, const Job& job) {
  std::vector<pin::FrameIndex> ids;
  for (const auto& name : job.frames) {
    pin::FrameIndex id = model.getFrameId(name, pin::BODY);
    if (id >= static_cast<pin::FrameIndex>(model.nframes)) id = model.getFrameId(name);
    if (id >= static_cast<pin::FrameIndex>(model.nframes)) fail("no frame '" + name + "'");
    ids.push_back(id);
  }
  return ids;
}

void values(const pin::Model& model, const Job& job) {
  pin::Data data(model);
  auto perm = permutation(model, job);
  auto fids = frame_ids(model, job);
  const int n = model.nv;
  std::printf("{\"nv\": %d, \"nframes_pinocchio\": %d, \"states\": [\n", n, model.nframes);
  for (size_t s = 0; s < job.states.size(); ++s) {
    const State& st = job.states[s];
    Vec q = to_pin(st.q, perm), v = to_pin(st.v, perm), a = to_pin(st.a, perm),
        tau = to_pin(st.tau, perm);
    pin::crba(model, data, q);
    symmetrize(data.M);
    Vec m(n * n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) m[i * n + j] = data.M(perm[i], perm[j]);
    std::printf("%s{", s ? ",\n" : "");
    print_vec("M", m);
    std::printf(", ");
    print_vec("rnea", to_pfaff(pin::rnea(model, data, q, v, a), perm));
    std::printf(", ");
    print_vec("nle", to_pfaff(pin::nonLinearEffects(model, data, q, v), perm));
    std::printf(", ");
    print_vec("gravity", to_pfaff(pin::computeGeneralizedGravity(model, data, q), perm));
    std::printf(", ");
    print_vec("aba", to_pfaff(pin::aba(model, data, q, v, tau), perm));
    pin::framesForwardKinematics(model, data, q);
    Vec f(12 * fids.size());
    for (size_t k = 0; k < fids.size(); ++k) {
      const auto& p = data.oMf[fids[k]];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) f[12 * k + 3 * i + j] = p.rotation()(i, j);
      for (int i = 0; i < 3; ++i) f[12 * k + 9 + i] = p.translation()[i];
    }
    std::printf(", ");
    print_vec("frames", f);
    std::printf("}");
  }
  std::printf("\n]}\n");
}

// Keeps the compiler from dropping a call whose results (in `data`) are never read.
template <class T>
inline void escape(T& x) {
  asm volatile("" : : "g"(&x) : "memory");
}

template <class F>
double batch_ns(F& f, long iters) {
  auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < iters; ++i) f();
  auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(iters);
}

// The median over `batches` batches of ns/call, each batch about target_ms long: the method
// of pfaff's src/bench.rs `ns_per_call`, which examples/pinocchio_peer.rs uses (calibrate by
// quadrupling the count until a batch takes target_ms / 4, then scale to target_ms).
template <class F>
double ns_per_call(F f, double target_ms, int batches) {
  long iters = 1;
  for (;;) {
    double ms = batch_ns(f, iters) * static_cast<double>(iters) * 1e-6;
    if (ms >= target_ms / 4.0 || iters >= (1L << 30)) {
      iters = std::max(1L, static_cast<long>(std::ceil(static_cast<double>(iters) * target_ms /
                                                       std::max(ms, 1e-6))));
      break;
    }
    iters *= 4;
  }
  std::vector<double> t;
  for (int b = 0; b < batches; ++b) t.push_back(batch_ns(f, iters));
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// The timing state of a job, the reduced model and its workspace (the binary's `time` mode and
// the extern "C" API below).
struct Handle {
  pin::Model model;
  pin::Data data;
  Vec q, v, a, tau;
  Handle(pin::Model m, const Job& job) : model(std::move(m)), data(model) {
    auto perm = permutation(model, job);
    const State& st = job.states[job.timing_state];
    q = to_pin(st.q, perm);
    v = to_pin(st.v, perm);
    a = to_pin(st.a, perm);
    tau = to_pin(st.tau, perm);
  }
};

constexpr int N_ALGS = 7;
const char* const ALG_NAMES[N_ALGS] = {"crba", "rnea",    "nle",           "gravity",
                                       "fk",   "aba",     "aba_derivatives"};

// Calls `use` with the body of one timed call of algorithm `alg` (0 crba, 1 rnea, 2 nle,
// 3 gravity, 4 fk, 5 aba, 6 aba_derivatives) at the handle's state; false for another `alg`.
// The one definition of what is timed, for `time` and for pfaff_pin_run.
template <class F>
bool with_alg(Handle& h, int alg, F&& use) {
  const pin::Model& model = h.model;
  pin::Data& data = h.data;
  switch (alg) {
    case 0:
      use([&] {
        pin::crba(model, data, h.q);
        symmetrize(data.M);
        escape(data);
      });
      return true;
    case 1:
      use([&] {
        pin::rnea(model, data, h.q, h.v, h.a);
        escape(data);
      });
      return true;
    case 2:
      use([&] {
        pin::nonLinearEffects(model, data, h.q, h.v);
        escape(data);
      });
      return true;
    case 3:
      use([&] {
        pin::computeGeneralizedGravity(model, data, h.q);
        escape(data);
      });
      return true;
    case 4:
      use([&] {
        pin::framesForwardKinematics(model, data, h.q);
        escape(data);
      });
      return true;
    case 5:
      use([&] {
        pin::aba(model, data, h.q, h.v, h.tau);
        escape(data);
      });
      return true;
    case 6:
      use([&] {
        pin::computeABADerivatives(model, data, h.q, h.v, h.tau);
        escape(data);
      });
      return true;
    default:
      return false;
  }
}

void timing(pin::Model model, const Job& job) {
  Handle h(std::move(model), job);
  std::printf("{\"nv\": %d, \"nframes_pinocchio\": %d, \"ns\": {", h.model.nv, h.model.nframes);
  for (int alg = 0; alg < N_ALGS; ++alg) {
    with_alg(h, alg, [&](auto body) {
      std::printf("%s\"%s\": %.3f", alg ? ", " : "", ALG_NAMES[alg],
                  ns_per_call(body, job.target_ms, job.batches));
    });
  }
  std::printf("}}\n");
}

}  // namespace

// The job's reduced model at its timing state, or null with the reason in `err`.
extern "C" void* pfaff_pin_open(const char* job_path, char* err, int err_len) {
  try {
    Job job = read_job(job_path);
    auto h = std::make_unique<Handle>(load_model(job), job);
    return h.release();
  } catch (const std::exception& e) {
    if (err && err_len > 0) std::snprintf(err, static_cast<size_t>(err_len), "%s", e.what());
    return nullptr;
  }
}

// `iters` calls of algorithm `alg` (see with_alg); 0, or -1 for an unknown algorithm.
extern "C" int pfaff_pin_run(void* handle, int alg, long iters) {
  bool known = with_alg(*static_cast<Handle*>(handle), alg, [&](auto body) {
    for (long i = 0; i < iters; ++i) body();
  });
  return known ? 0 : -1;
}

extern "C" void pfaff_pin_close(void* handle) { delete static_cast<Handle*>(handle); }

int main(int argc, char** argv) {
  if (argc != 3 || (std::string(argv[2]) != "values" && std::string(argv[2]) != "time")) {
    std::fprintf(stderr, "usage: %s <job.txt> values|time\n", argv[0]);
    return 2;
  }
  try {
    Job job = read_job(argv[1]);
    pin::Model model = load_model(job);
    if (std::string(argv[2]) == "values")
      values(model, job);
    else
      timing(std::move(model), job);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pinocchio bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
