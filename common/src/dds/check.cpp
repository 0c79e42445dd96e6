#include "navint/dds/check.hpp"

#include <filesystem>

namespace navint::dds {

std::string_view return_code_name(const eprosima::fastrtps::types::ReturnCode_t& code) {
    using RC = eprosima::fastrtps::types::ReturnCode_t;
    switch (code()) {
        case RC::RETCODE_OK:
            return "RETCODE_OK";
        case RC::RETCODE_ERROR:
            return "RETCODE_ERROR";
        case RC::RETCODE_UNSUPPORTED:
            return "RETCODE_UNSUPPORTED";
        case RC::RETCODE_BAD_PARAMETER:
            return "RETCODE_BAD_PARAMETER";
        case RC::RETCODE_PRECONDITION_NOT_MET:
            return "RETCODE_PRECONDITION_NOT_MET";
        case RC::RETCODE_OUT_OF_RESOURCES:
            return "RETCODE_OUT_OF_RESOURCES";
        case RC::RETCODE_NOT_ENABLED:
            return "RETCODE_NOT_ENABLED";
        case RC::RETCODE_IMMUTABLE_POLICY:
            return "RETCODE_IMMUTABLE_POLICY";
        case RC::RETCODE_INCONSISTENT_POLICY:
            return "RETCODE_INCONSISTENT_POLICY";
        case RC::RETCODE_ALREADY_DELETED:
            return "RETCODE_ALREADY_DELETED";
        case RC::RETCODE_TIMEOUT:
            return "RETCODE_TIMEOUT";
        case RC::RETCODE_NO_DATA:
            return "RETCODE_NO_DATA";
        case RC::RETCODE_ILLEGAL_OPERATION:
            return "RETCODE_ILLEGAL_OPERATION";
        default:
            return "unknown return code";
    }
}

void fail(std::string_view what, std::string_view why, const CallSite& where) {
    const std::string file = std::filesystem::path(where.file).filename().string();
    throw DdsError("DDS: " + std::string(what) + " failed: " + std::string(why) + " (" + file + ":" +
                   std::to_string(where.line) + ")");
}

}  // namespace navint::dds
