#pragma once
// A zip archive written with libzip, entries from memory or from files.
#include <filesystem>
#include <string>
#include <deque>

struct zip;

namespace gravelsim::fmi {

class ZipArchive {
public:
    // Creates (or truncates) `path`; throws std::runtime_error with libzip's reason.
    explicit ZipArchive(const std::filesystem::path& path);
    ~ZipArchive();  // discards an archive that was not closed
    ZipArchive(const ZipArchive&) = delete;
    ZipArchive& operator=(const ZipArchive&) = delete;

    void add_text(const std::string& name, std::string text);
    void add_file(const std::string& name, const std::filesystem::path& file);
    // Writes the archive out; throws on failure.
    void close();

private:
    ::zip* archive_ = nullptr;
    std::filesystem::path path_;
    std::deque<std::string> texts_;  // libzip reads the buffers at close(); a deque never moves them
};

}  // namespace gravelsim::fmi
