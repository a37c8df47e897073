#include "plant/fixed_size_vector_ops.hpp"

#include <nvector/nvector_serial.h>

#include <cmath>
#include <stdexcept>

#include "plant/plant_state.hpp"

namespace kurmet::plant {
namespace {

constexpr int kN = kNumStates;

inline realtype* Data(N_Vector v) {
  return NV_DATA_S(v);
}

void LinearSum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const realtype *xd = Data(x), *yd = Data(y);
  realtype* zd = Data(z);
  for (int j = 0; j < kN; ++j) zd[j] = a * xd[j] + b * yd[j];
}

void Const(realtype c, N_Vector z) {
  realtype* zd = Data(z);
  for (int j = 0; j < kN; ++j) zd[j] = c;
}

void Scale(realtype c, N_Vector x, N_Vector z) {
  const realtype* xd = Data(x);
  realtype* zd = Data(z);
  for (int j = 0; j < kN; ++j) zd[j] = c * xd[j];
}

int LinearCombination(int nvec, realtype* c, N_Vector* X, N_Vector z) {
  // Element by element, so z may be one of the X (SUNDIALS passes z == X[0]).
  realtype sum[kN];
  const realtype* x0 = Data(X[0]);
  for (int j = 0; j < kN; ++j) sum[j] = c[0] * x0[j];
  for (int i = 1; i < nvec; ++i) {
    const realtype* xi = Data(X[i]);
    for (int j = 0; j < kN; ++j) sum[j] += c[i] * xi[j];
  }
  realtype* zd = Data(z);
  for (int j = 0; j < kN; ++j) zd[j] = sum[j];
  return 0;
}

int ScaleAddMulti(int nvec, realtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  const realtype* xd = Data(x);
  for (int i = 0; i < nvec; ++i) {
    const realtype* yd = Data(Y[i]);
    realtype* zd = Data(Z[i]);
    for (int j = 0; j < kN; ++j) zd[j] = a[i] * xd[j] + yd[j];
  }
  return 0;
}

int ConstVectorArray(int nvec, realtype c, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) Const(c, Z[i]);
  return 0;
}

realtype WSqrSumLocal(N_Vector x, N_Vector w) {
  const realtype *xd = Data(x), *wd = Data(w);
  realtype sum = 0;
  for (int j = 0; j < kN; ++j) {
    const realtype p = xd[j] * wd[j];
    sum += p * p;
  }
  return sum;
}

realtype WrmsNorm(N_Vector x, N_Vector w) {
  return std::sqrt(WSqrSumLocal(x, w) / kN);
}

}  // namespace

void UseFixedSizeVectorOps(N_Vector v) {
  if (N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL || N_VGetLength(v) != kN) {
    throw std::invalid_argument("UseFixedSizeVectorOps: needs a serial vector of the state length");
  }
  v->ops->nvlinearsum = LinearSum;
  v->ops->nvconst = Const;
  v->ops->nvscale = Scale;
  v->ops->nvlinearcombination = LinearCombination;
  v->ops->nvscaleaddmulti = ScaleAddMulti;
  v->ops->nvconstvectorarray = ConstVectorArray;
  v->ops->nvwsqrsumlocal = WSqrSumLocal;
  v->ops->nvwrmsnorm = WrmsNorm;
}

}  // namespace kurmet::plant
