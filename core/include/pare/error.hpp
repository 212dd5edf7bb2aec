#pragma once
/// @file error.hpp
/// @brief Exception types thrown by pare_core and the layers above it.
/// @note Poor registrations are results (RegistrationStatus), never exceptions; these types are
///       for contract violations, unreadable files and broken models.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace pare {

/// @brief Base class of every exception PARE Workbench throws on purpose.
class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// @brief A caller passed data or settings that cannot be used (empty cloud, bad voxel size...).
class InvalidInput : public Error {
public:
  using Error::Error;
};

/// @brief A file could not be read or written. The message always names the file and the problem:
///        "<file>: <problem>".
class IoError : public Error {
public:
  IoError(const std::filesystem::path& file, const std::string& problem)
      : Error(file.string() + ": " + problem), file_(file), problem_(problem) {}
  [[nodiscard]] const std::filesystem::path& file() const noexcept { return file_; }
  [[nodiscard]] const std::string& problem() const noexcept { return problem_; }

private:
  std::filesystem::path file_;
  std::string problem_;
};

/// @brief A model/weights file is missing, corrupt, or does not match the requested config.
class ModelLoadError : public IoError {
public:
  using IoError::IoError;
};

}  // namespace pare
