// Errors are values with context: what went wrong, where, and with which
// value. The Lua layer turns them into Lua errors; the core never prints.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace grainlab {

// A bad argument or parameter: names the function, the field and the value.
class InputError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// A run that cannot go on: NaN, a body leaving the domain, an unstable step.
class RunError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

template <typename... Parts>
std::string message(const Parts&... parts) {
    std::ostringstream out;
    out.precision(10);
    (out << ... << parts);
    return out.str();
}

// Raise an InputError "where: field must be ..., got value" unless ok.
template <typename T>
void require(bool ok, const char* where, const char* field, const char* must, const T& value) {
    if (!ok) throw InputError(message(where, ": ", field, " must be ", must, ", got ", value));
}

// One component of a vector or a range: each is checked on its own, so that
// the error names the component that is wrong, with its own value.
inline void require_finite(double value, const char* where, const char* field) {
    require(std::isfinite(value), where, field, "finite", value);
}

}  // namespace grainlab
