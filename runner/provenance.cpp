#include "runner/provenance.hpp"

#include <ctime>

namespace grainlab::runner {

std::string utc_now() {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return text;
}

io::AttributeList Provenance::ended() const {
    io::AttributeList out = attributes;
    out.emplace_back("ended_at", utc_now());
    out.emplace_back("wall_seconds",
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    return out;
}

}  // namespace grainlab::runner
