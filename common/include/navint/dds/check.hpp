#pragma once
// The one checking helper for Fast DDS calls: every call that can fail goes through `check` or
// `check_created`, which throw DdsError naming what failed and where (set-up time only).

#include "navint/common/error.hpp"

#include <fastrtps/types/TypesBase.h>

#include <string>
#include <string_view>

namespace navint::dds {

class DdsError : public Error {
public:
    using Error::Error;
};

/// Where a call was made (std::source_location's file and line; clang 14 with libstdc++ 12 — the
/// fuzzing build — has no std::source_location, while both compilers have these builtins).
struct CallSite {
    const char* file = "";
    unsigned line = 0;
    static constexpr CallSite current(const char* file = __builtin_FILE(), unsigned line = __builtin_LINE()) {
        return {file, line};
    }
};

/// Human name of a Fast DDS return code ("RETCODE_BAD_PARAMETER").
std::string_view return_code_name(const eprosima::fastrtps::types::ReturnCode_t& code);

[[noreturn]] void fail(std::string_view what, std::string_view why, const CallSite& where = CallSite::current());

/// Throws DdsError unless `code` is RETCODE_OK.
inline void check(const eprosima::fastrtps::types::ReturnCode_t& code, std::string_view what,
                  const CallSite& where = CallSite::current()) {
    if (code != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) fail(what, return_code_name(code), where);
}

/// Throws DdsError when a `create_*` call returned nullptr; returns the pointer otherwise.
template <class T>
T* check_created(T* created, std::string_view what, const CallSite& where = CallSite::current()) {
    if (created == nullptr) fail(what, "returned nullptr (see the Fast DDS log above for the reason)", where);
    return created;
}

}  // namespace navint::dds
