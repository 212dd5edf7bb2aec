#pragma once
// Helpers for the PARE-Net parity tests against ../shared/fixtures/parity (see its README).

#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace pare::test {

/// ../shared/fixtures/parity
std::filesystem::path parityDir();

/// Loads parityDir()/@p rel. Index tensors (int32) come back as int64, masks (uint8) as bool.
torch::Tensor fixture(const std::string& rel);

/// Loads every parameter and buffer of @p module from a fixture weights folder: @p folder holds
/// `weights/index.json` (key -> file, relative to @p folder). @p prefix is prepended to the
/// module's own names (e.g. "backbone."). Fails (QFAIL-style exception) on a missing key or a
/// shape mismatch.
void loadFixtureWeights(torch::nn::Module& module, const std::filesystem::path& folder,
                        const std::string& prefix = "");

/// Max |a - b| (inf if shapes differ).
double maxAbsDiff(const torch::Tensor& a, const torch::Tensor& b);

/// "shape [..] vs [..], max |diff| x at index i" for messages.
std::string describeDiff(const torch::Tensor& actual, const torch::Tensor& expected);

/// One cloud's rows of a stacked fixture tensor (ref rows first; @p lengths = [nRef, nSrc]).
torch::Tensor cloudRows(const torch::Tensor& stacked, const torch::Tensor& lengths, bool ref);

/// @p t with one zero row appended (the padding row patch indices point at).
torch::Tensor padded(const torch::Tensor& t);

/// [P, K, ...] gather of rows that already end with the padding row, by patch indices [P, K].
torch::Tensor gatherPaddedRows(const torch::Tensor& paddedRows, const torch::Tensor& indices);

/// Central differences (step @p h, no grad) of @p objective at entries @p entries(numel) of each
/// tensor of @p inputs (set and restored in place) against @p analytic[i] at the same entries:
/// "" when |numeric - analytic| <= @p tol · max(1, |numeric|) everywhere, else the first mismatch
/// as text. Adds the number of entries compared to @p checked.
std::string finiteDifferenceMismatch(const std::function<torch::Tensor()>& objective,
                                     const std::vector<torch::Tensor>& inputs,
                                     const std::vector<torch::Tensor>& analytic,
                                     const std::function<std::vector<int64_t>(int64_t)>& entries,
                                     double h, double tol, int& checked);

}  // namespace pare::test

#define PARE_REQUIRE_FIXTURES(rel)                                                          \
  do {                                                                                      \
    const auto pare_fx_path_ = ::pare::test::parityDir() / (rel);                           \
    if (!std::filesystem::exists(pare_fx_path_)) {                                          \
      QSKIP(qPrintable(QString("parity fixtures not found: %1 (needs ../shared beside the " \
                               "checkout)")                                                 \
                           .arg(QString::fromStdString(pare_fx_path_.string()))));          \
    }                                                                                       \
  } while (false)

/// Same shape and max |actual - expected| <= atol.
#define PARE_EXPECT_TENSOR_NEAR(actual, expected, atol)                                 \
  do {                                                                                  \
    const double pare_diff_ = ::pare::test::maxAbsDiff((actual), (expected));           \
    QVERIFY2(pare_diff_ <= (atol),                                                      \
             qPrintable(QString("%1 vs %2: %3 (atol %4)")                               \
                            .arg(#actual, #expected,                                    \
                                 QString::fromStdString(                                \
                                     ::pare::test::describeDiff((actual), (expected)))) \
                            .arg(atol)));                                               \
  } while (false)
