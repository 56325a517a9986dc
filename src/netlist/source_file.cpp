#include "source_file.hpp"

#include <cerrno>
#include <cstdio>
#include <algorithm>
#include <memory>

namespace gravelsim::netlist::detail {

std::error_code read_whole_file(const std::filesystem::path& path, std::string& out) {
    // stdio rather than iostreams: it reports why it failed through errno.
    errno = 0;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!file) return std::error_code(errno ? errno : ENOENT, std::generic_category());
    out.clear();
    // Read straight into a string of the file's size: growing it by doubling
    // would need up to three times the file's size at the moment it
    // reallocates, and a bounce buffer costs a copy of the whole text. The
    // size is only a hint (a file may grow while read, a pipe has none).
    std::error_code size_error;
    const std::uintmax_t size = std::filesystem::file_size(path, size_error);
    std::size_t want = !size_error && size < out.max_size() / 2 ? static_cast<std::size_t>(size) + 1 : 1 << 16;
    std::size_t have = 0;
    for (;;) {
        out.resize(have + want);
        std::size_t got = std::fread(out.data() + have, 1, want, file.get());
        have += got;
        if (got < want) break;
        want = std::max<std::size_t>(want, 1 << 16);
    }
    out.resize(have);
    // A directory opens fine on Linux and fails on the first read (EISDIR).
    if (std::ferror(file.get())) return std::error_code(errno ? errno : EIO, std::generic_category());
    return {};
}

std::filesystem::path file_identity(const std::filesystem::path& path) {
    std::error_code ec;
    std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
    if (!ec) return canonical;
    std::filesystem::path absolute = std::filesystem::absolute(path, ec);
    return ec ? path.lexically_normal() : absolute.lexically_normal();
}

}  // namespace gravelsim::netlist::detail
