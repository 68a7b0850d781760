#include "io/sha256.hpp"

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace grainlab::io {
namespace {

__extension__ typedef unsigned __int128 Wide;   // exact products up to 2^128

// The constants are the first 32 bits of the fractional parts of the square
// roots (initial hash) and cube roots (round constants) of the first primes,
// computed here in exact integer arithmetic rather than typed in: floor of
// root(p * 2^(32 k)) by bisection, k = 2 (square) or 3 (cube).
Wide integer_root(Wide value, int degree) {
    Wide low = 0, high = Wide(1) << (degree == 2 ? 64 : 43);
    while (high - low > 1) {
        const Wide mid = (low + high) / 2;
        Wide power = mid;
        for (int d = 1; d < degree; ++d) power *= mid;
        (power <= value ? low : high) = mid;
    }
    return low;
}

std::uint32_t fraction_bits(unsigned prime, int degree) {
    const Wide scaled = Wide(prime) << (32 * degree);
    return static_cast<std::uint32_t>(integer_root(scaled, degree));   // the low 32 bits: the fraction
}

template <std::size_t N>
std::array<std::uint32_t, N> prime_constants(int degree) {
    std::array<std::uint32_t, N> out{};
    unsigned candidate = 2;
    for (std::size_t k = 0; k < N; ++candidate) {
        bool prime = true;
        for (unsigned d = 2; d * d <= candidate; ++d) prime = prime && candidate % d != 0;
        if (prime) out[k++] = fraction_bits(candidate, degree);
    }
    return out;
}

std::uint32_t rotr(std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

class Sha256 {
public:
    void update(const unsigned char* data, std::size_t size) {
        length_ += size;
        while (size > 0) {
            const std::size_t take = std::min(size, block_.size() - filled_);
            std::memcpy(block_.data() + filled_, data, take);
            filled_ += take;
            data += take;
            size -= take;
            if (filled_ == block_.size()) {
                compress();
                filled_ = 0;
            }
        }
    }

    std::string hex() {
        const std::uint64_t bits = length_ * 8;
        const unsigned char one = 0x80, zero = 0;
        update(&one, 1);
        while (filled_ != 56) update(&zero, 1);
        unsigned char tail[8];
        for (int i = 0; i < 8; ++i) tail[i] = static_cast<unsigned char>(bits >> (56 - 8 * i));
        update(tail, 8);
        static const char digits[] = "0123456789abcdef";
        std::string out;
        for (const std::uint32_t word : state_)
            for (int shift = 28; shift >= 0; shift -= 4) out += digits[(word >> shift) & 0xf];
        return out;
    }

private:
    void compress() {
        static const std::array<std::uint32_t, 64> k = prime_constants<64>(3);
        std::array<std::uint32_t, 64> w{};
        for (int i = 0; i < 16; ++i)
            w[i] = std::uint32_t(block_[4 * i]) << 24 | std::uint32_t(block_[4 * i + 1]) << 16 |
                   std::uint32_t(block_[4 * i + 2]) << 8 | std::uint32_t(block_[4 * i + 3]);
        for (int i = 16; i < 64; ++i) {
            const std::uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
            const std::uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
            w[i] = w[i - 16] + s0 + w[i - 7] + s1;
        }
        std::array<std::uint32_t, 8> v = state_;
        for (int i = 0; i < 64; ++i) {
            const std::uint32_t s1 = rotr(v[4], 6) ^ rotr(v[4], 11) ^ rotr(v[4], 25);
            const std::uint32_t choice = (v[4] & v[5]) ^ (~v[4] & v[6]);
            const std::uint32_t t1 = v[7] + s1 + choice + k[i] + w[i];
            const std::uint32_t s0 = rotr(v[0], 2) ^ rotr(v[0], 13) ^ rotr(v[0], 22);
            const std::uint32_t majority = (v[0] & v[1]) ^ (v[0] & v[2]) ^ (v[1] & v[2]);
            const std::uint32_t t2 = s0 + majority;
            v = {t1 + t2, v[0], v[1], v[2], v[3] + t1, v[4], v[5], v[6]};
        }
        for (int i = 0; i < 8; ++i) state_[i] += v[i];
    }

    std::array<std::uint32_t, 8> state_ = prime_constants<8>(2);
    std::array<unsigned char, 64> block_{};
    std::size_t filled_ = 0;
    std::uint64_t length_ = 0;
};

}  // namespace

std::string sha256_hex(const std::string& bytes) {
    Sha256 h;
    h.update(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
    return h.hex();
}

std::string sha256_file_hex(const std::string& path) {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (!file) throw std::runtime_error("sha256: cannot read '" + path + "': " + std::strerror(errno));
    Sha256 h;
    unsigned char buffer[1 << 16];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0) h.update(buffer, n);
    const bool failed = std::ferror(file) != 0;
    std::fclose(file);
    if (failed) throw std::runtime_error("sha256: cannot read '" + path + "'");
    return h.hex();
}

}  // namespace grainlab::io
