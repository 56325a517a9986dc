#include "zip_archive.hpp"

#include <stdexcept>

#include <fmt/format.h>
#include <zip.h>

namespace gravelsim::fmi {

ZipArchive::ZipArchive(const std::filesystem::path& path) : path_(path) {
    int error = 0;
    archive_ = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
    if (archive_ == nullptr) {
        zip_error_t reason;
        zip_error_init_with_code(&reason, error);
        std::string text = zip_error_strerror(&reason);
        zip_error_fini(&reason);
        throw std::runtime_error(fmt::format("cannot create {}: {}", path.string(), text));
    }
}

ZipArchive::~ZipArchive() {
    if (archive_ != nullptr) zip_discard(archive_);
}

void ZipArchive::add_text(const std::string& name, std::string text) {
    texts_.push_back(std::move(text));
    const std::string& kept = texts_.back();
    zip_source_t* source = zip_source_buffer(archive_, kept.data(), kept.size(), 0);
    if (source == nullptr || zip_file_add(archive_, name.c_str(), source, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8) < 0) {
        if (source != nullptr) zip_source_free(source);
        throw std::runtime_error(fmt::format("cannot add {} to {}: {}", name, path_.string(), zip_strerror(archive_)));
    }
}

void ZipArchive::add_file(const std::string& name, const std::filesystem::path& file) {
    zip_source_t* source = zip_source_file(archive_, file.c_str(), 0, -1);
    if (source == nullptr || zip_file_add(archive_, name.c_str(), source, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8) < 0) {
        if (source != nullptr) zip_source_free(source);
        throw std::runtime_error(fmt::format("cannot add {} to {}: {}", file.string(), path_.string(),
                                             zip_strerror(archive_)));
    }
}

void ZipArchive::close() {
    if (zip_close(archive_) < 0)
        throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), zip_strerror(archive_)));
    archive_ = nullptr;
}

}  // namespace gravelsim::fmi
