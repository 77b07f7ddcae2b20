#pragma once
// Bad user input (files, fields, flags): the CLI maps this to exit code 2.
#include <stdexcept>
#include <string>

namespace twinpick {

class InputError : public std::runtime_error {
 public:
  // source: the file (or "--flag"); field: the offending field path; message: what is wrong and the allowed range.
  InputError(const std::string& source, const std::string& field, const std::string& message)
      : std::runtime_error(Format(source, field, message)) {}

 private:
  static std::string Format(const std::string& source, const std::string& field,
                            const std::string& message) {
    std::string text = source.empty() ? std::string("input") : source;
    if (!field.empty()) text += ": field '" + field + "'";
    return text + ": " + message;
  }
};

}  // namespace twinpick
