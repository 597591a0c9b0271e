// Copyright 2026 The spherecover Authors.
// Private to the Python bindings: numpy <-> Eigen conversions with the
// library's error contract, and GIL-safe Python callables.
//
// Inputs are taken as py::object and converted here, not by pybind11's
// Eigen caster, so that a wrong shape, a NaN or a non-numeric argument
// raises spherecover.InvalidArgumentError (a ValueError) whose message names
// the argument, the entry and the value, as the C++ library's messages do,
// instead of pybind11's generic "incompatible function arguments" TypeError.
// Batches of points are (count x dim) row-major arrays; a single point may
// be passed as a 1-D (dim,) array and then comes back 1-D.
#ifndef SPHERECOVER_PYTHON_CONVERSIONS_H_
#define SPHERECOVER_PYTHON_CONVERSIONS_H_

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "spherecover/core/error.h"

namespace spherecover::python {

namespace py = pybind11;

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

inline std::string ShapeString(const py::array& a) {
  std::ostringstream os;
  os << '(';
  for (py::ssize_t i = 0; i < a.ndim(); ++i) os << (i ? ", " : "") << a.shape(i);
  os << (a.ndim() == 1 ? ",)" : ")");
  return os.str();
}

// Any array-like of real numbers as a C-contiguous double array; throws
// InvalidArgumentError naming `name` for None, strings, complex numbers and
// objects numpy cannot convert.
inline DoubleArray AsArray(const py::handle& obj, const std::string& name) {
  if (obj.is_none())
    throw InvalidArgumentError(name + ": expected an array of real numbers, got None");
  if (py::isinstance<py::str>(obj) || py::isinstance<py::bytes>(obj))
    throw InvalidArgumentError(name + ": expected an array of real numbers, got a string");
  py::array raw = py::array::ensure(obj);
  if (!raw) {
    PyErr_Clear();
    throw InvalidArgumentError(name + ": expected an array of real numbers, got " +
                               std::string(Py_TYPE(obj.ptr())->tp_name));
  }
  const char kind = raw.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b')
    throw InvalidArgumentError(name + ": expected an array of real numbers, got dtype " +
                               std::string(py::str(raw.dtype())));
  DoubleArray a = DoubleArray::ensure(raw);
  if (!a) {
    PyErr_Clear();
    throw InvalidArgumentError(name + ": cannot convert to an array of doubles");
  }
  return a;
}

inline void CheckFinite(const double* data, py::ssize_t count, py::ssize_t cols,
                        const std::string& name, bool two_d) {
  for (py::ssize_t i = 0; i < count; ++i) {
    if (std::isfinite(data[i])) continue;
    std::ostringstream os;
    os << name << '[';
    if (two_d)
      os << i / cols << ", " << i % cols;
    else
      os << i;
    os << "] = " << data[i] << " is not finite";
    throw InvalidArgumentError(os.str());
  }
}

// A vector of `size` entries (-1: any size >= 0). A 0-d array (a scalar) is
// accepted as a vector of one entry.
inline Eigen::VectorXd ToVector(const py::handle& obj, const std::string& name,
                                Eigen::Index size = -1, bool finite = true) {
  DoubleArray a = AsArray(obj, name);
  if (a.ndim() > 1 || (a.ndim() == 0 && size != 1 && size != -1)) {
    std::ostringstream os;
    os << name << ": expected a 1-D array";
    if (size >= 0) os << " of " << size << " entries";
    os << ", got shape " << ShapeString(a);
    throw InvalidArgumentError(os.str());
  }
  const Eigen::Index n = a.ndim() == 0 ? 1 : a.shape(0);
  if (size >= 0 && n != size) {
    std::ostringstream os;
    os << name << ": expected " << size << " entries, got shape " << ShapeString(a);
    throw InvalidArgumentError(os.str());
  }
  if (finite) CheckFinite(a.data(), n, 1, name, false);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

// A rows x cols matrix (-1: any).
inline RowMatrix ToMatrix(const py::handle& obj, const std::string& name, Eigen::Index rows = -1,
                          Eigen::Index cols = -1, bool finite = true) {
  DoubleArray a = AsArray(obj, name);
  if (a.ndim() != 2 || (rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols)) {
    std::ostringstream os;
    os << name << ": expected a 2-D array of shape (" << (rows >= 0 ? std::to_string(rows) : "m")
       << ", " << (cols >= 0 ? std::to_string(cols) : "n") << "), got shape " << ShapeString(a);
    throw InvalidArgumentError(os.str());
  }
  if (finite) CheckFinite(a.data(), a.size(), a.shape(1), name, true);
  return Eigen::Map<const RowMatrix>(a.data(), a.shape(0), a.shape(1));
}

// A batch of points: (count, dim), or one point (dim,) when *one_d is set.
inline RowMatrix ToPoints(const py::handle& obj, const std::string& name, Eigen::Index dim,
                          bool* one_d) {
  DoubleArray a = AsArray(obj, name);
  if (!((a.ndim() == 1 && a.shape(0) == dim) || (a.ndim() == 2 && a.shape(1) == dim))) {
    std::ostringstream os;
    os << name << ": expected shape (m, " << dim << ") or (" << dim << ",), got " << ShapeString(a);
    throw InvalidArgumentError(os.str());
  }
  *one_d = a.ndim() == 1;
  const Eigen::Index m = *one_d ? 1 : a.shape(0);
  CheckFinite(a.data(), a.size(), dim, name, !*one_d);
  return Eigen::Map<const RowMatrix>(a.data(), m, dim);
}

// Results: C-contiguous numpy arrays (copies).
inline py::array_t<double> ToNumpy(const RowMatrix& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  if (m.size() > 0) std::copy(m.data(), m.data() + m.size(), out.mutable_data());
  return out;
}
inline py::array_t<double> ToNumpy(const Eigen::VectorXd& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  if (v.size() > 0) std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}
inline py::array_t<double> ToNumpy(const std::vector<double>& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}
// A batch result back in the caller's shape.
inline py::array_t<double> PointsResult(const RowMatrix& m, bool one_d) {
  if (!one_d) return ToNumpy(m);
  return ToNumpy(Eigen::VectorXd(m.row(0).transpose()));
}
// dim x N columns (the library's layout of centres) -> (N, dim) rows.
inline py::array_t<double> ColumnsToRows(const Eigen::MatrixXd& columns) {
  return ToNumpy(RowMatrix(columns.transpose()));
}
// A list of states -> (count, dim); dim is used when the list is empty.
inline py::array_t<double> StackRows(const std::vector<Eigen::VectorXd>& rows, Eigen::Index dim) {
  const Eigen::Index d = rows.empty() ? dim : rows.front().size();
  RowMatrix m(static_cast<Eigen::Index>(rows.size()), d);
  for (std::size_t i = 0; i < rows.size(); ++i)
    m.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
  return ToNumpy(m);
}

// A Python object that C++ code may copy, keep and destroy on any thread.
// The library copies std::functions freely (a System is copied into every
// policy), and on threads that do not hold the GIL; copying a py::object
// there would touch its reference count unguarded. A shared_ptr to this
// holder is copied instead (an atomic count), and the Python reference is
// dropped with the GIL held, when the last copy goes.
struct __attribute__((visibility("hidden"))) PyRef {
  explicit PyRef(py::object o) : obj(std::move(o)) {}
  PyRef(const PyRef&) = delete;
  PyRef& operator=(const PyRef&) = delete;
  ~PyRef() {
    if (!Py_IsInitialized()) {
      obj.release();  // the interpreter is gone: leak rather than crash
      return;
    }
    py::gil_scoped_acquire gil;
    obj = py::object();
  }
  py::object obj;
};

// A file or directory argument: a str or an os.PathLike (pathlib.Path), as
// Python's own file functions take (os.fspath); anything else raises
// InvalidArgumentError naming the argument.
inline std::string PathArg(const py::handle& obj, const std::string& name) {
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  py::object p;
  try {
    p = py::module_::import("os").attr("fspath")(obj);
  } catch (const py::error_already_set&) {
    throw InvalidArgumentError(name + ": expected a str or os.PathLike, got " +
                               std::string(Py_TYPE(obj.ptr())->tp_name));
  }
  if (!py::isinstance<py::str>(p))
    throw InvalidArgumentError(name + ": expected a str path, got bytes");
  return p.cast<std::string>();
}

// Ctrl-C in a call that released the GIL (docs/python.md, "Interrupts").
// Python's SIGINT handler only sets a flag; the KeyboardInterrupt is raised
// when the main thread next runs Python code or calls PyErr_CheckSignals,
// which a C++ loop without the GIL never does. The library's own stop hooks
// (ClosedLoopOptions::stop, SimulationOptions::stop) call this: it takes the
// GIL at most every kInterval (the first call checks at once), calls
// PyErr_CheckSignals, and on an error keeps it (so that no Python code run
// later on this thread sees it set) and answers true from then on; the
// binding then raises it with RaiseIfInterrupted once the GIL is back. Off
// the main thread PyErr_CheckSignals is a no-op, so so is this. The hooks
// it serves run on the calling thread only, so its state needs no lock; it
// is shared through a shared_ptr because the library copies its
// std::functions.
class __attribute__((visibility("hidden"))) InterruptCheck {
 public:
  // 100 ms: an interrupt is seen within a tenth of a second of the next
  // check, and a hook called at every integrator step takes the GIL at most
  // ten times a second, so Python callbacks on other threads barely wait.
  static constexpr std::chrono::milliseconds kInterval{100};

  // Called without the GIL.
  bool operator()() {
    if (interrupted_) return true;
    const auto now = std::chrono::steady_clock::now();
    if (checked_ && now - last_ < kInterval) return false;
    checked_ = true;
    last_ = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      error_ = std::make_unique<py::error_already_set>();  // fetches and clears it
      interrupted_ = true;
    }
    return interrupted_;
  }
  bool interrupted() const { return interrupted_; }
  // With the GIL held: raises the kept exception (KeyboardInterrupt, or
  // whatever a signal handler raised) if there is one.
  void RaiseIfInterrupted() {
    if (interrupted_) throw *error_;
  }

 private:
  bool interrupted_ = false;
  bool checked_ = false;
  std::chrono::steady_clock::time_point last_;
  std::unique_ptr<py::error_already_set> error_;
};

// Bindings of the two translation units.
void BindLatticeAndCover(py::module_& m);
void BindMpc(py::module_& m);

}  // namespace spherecover::python

#endif  // SPHERECOVER_PYTHON_CONVERSIONS_H_
