#pragma once
// The one checking helper for Fast DDS calls: every call that can fail goes through `check` or
// `check_created`, which throw DdsError naming what failed and where (set-up time only).

#include "navint/common/error.hpp"

#include <fastrtps/types/TypesBase.h>

#include <source_location>
#include <string>
#include <string_view>

namespace navint::dds {

class DdsError : public Error {
public:
    using Error::Error;
};

/// Human name of a Fast DDS return code ("RETCODE_BAD_PARAMETER").
std::string_view return_code_name(const eprosima::fastrtps::types::ReturnCode_t& code);

[[noreturn]] void fail(std::string_view what, std::string_view why,
                       const std::source_location& where = std::source_location::current());

/// Throws DdsError unless `code` is RETCODE_OK.
inline void check(const eprosima::fastrtps::types::ReturnCode_t& code, std::string_view what,
                  const std::source_location& where = std::source_location::current()) {
    if (code != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) fail(what, return_code_name(code), where);
}

/// Throws DdsError when a `create_*` call returned nullptr; returns the pointer otherwise.
template <class T>
T* check_created(T* created, std::string_view what,
                 const std::source_location& where = std::source_location::current()) {
    if (created == nullptr) fail(what, "returned nullptr (see the Fast DDS log above for the reason)", where);
    return created;
}

}  // namespace navint::dds
