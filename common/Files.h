// Files as btit reads and writes them. An input must be a regular file: its type is checked
// before it is opened and again on the open descriptor, which is opened without blocking, so a
// FIFO, a device (/dev/zero), a directory or a socket is refused instead of read forever. An
// output is written whole to a temporary file beside it and renamed over it, so a reader sees
// the old file or the new one, never a part; a failed write leaves the old file as it was.
// Every failure is an InputError naming the path and the operating system's reason.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

#include "common/Error.h"

namespace btit {

/// The operating system's reason for an errno value ("No space left on device").
inline std::string osReason(int error) {
  return std::strerror(error);
}

/// Largest input file btit reads whole (problem, world, descriptor): 256 MiB. A world of
/// 1,000,000 boxes (the most a world may hold) is about 80 MB of JSON.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{256} << 20;

/// What a file that is not a regular one is, for messages ("a FIFO", "a directory").
inline std::string fileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

/// The identity of a file (device and inode), to tell whether two paths name the same file.
struct FileIdentity {
  dev_t device = 0;
  ino_t inode = 0;
  bool operator==(const FileIdentity&) const = default;
};

/// The identity of the file at path (symbolic links followed), or nothing when there is none.
inline std::optional<FileIdentity> fileIdentity(const std::string& path) {
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0) {
    return std::nullopt;
  }
  return FileIdentity{status.st_dev, status.st_ino};
}

/// A regular file open for reading. The constructor refuses (InputError "PATH: WHAT: reason")
/// a path that does not exist, cannot be reached (a symbolic link loop, a permission), or is
/// not a regular file; what says what the file was to be ("cannot open the problem file").
class InputFile {
 public:
  InputFile(const std::string& path, const std::string& what) : path_(path), what_(what) {
    struct stat before {};
    if (::stat(path.c_str(), &before) != 0) {
      fail(osReason(errno));
    }
    if (!S_ISREG(before.st_mode)) {
      fail("it is " + fileKind(before.st_mode) + ", not a regular file");
    }
    // Non-blocking, so that a FIFO put in its place since the check cannot hang the open.
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd_ < 0) {
      fail(osReason(errno));
    }
    struct stat opened {};
    if (::fstat(fd_, &opened) != 0) {
      fail(osReason(errno));
    }
    if (!S_ISREG(opened.st_mode)) {
      fail("it is " + fileKind(opened.st_mode) + ", not a regular file");
    }
    identity_ = {opened.st_dev, opened.st_ino};
    // Reads of a regular file never block; clearing the flag keeps them plain.
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
  }
  ~InputFile() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// The open descriptor.
  int fd() const { return fd_; }
  /// The file's path as given.
  const std::string& path() const { return path_; }
  /// Device and inode of the opened file.
  const FileIdentity& identity() const { return identity_; }

  /// Up to size bytes appended to into; 0 at the end of the file. Throws InputError on a read
  /// error (EIO, EISDIR of a /proc entry...).
  std::size_t read(std::string& into, std::size_t size) {
    const std::size_t old = into.size();
    into.resize(old + size);
    for (;;) {
      const ssize_t count = ::read(fd_, into.data() + old, size);
      if (count >= 0) {
        into.resize(old + static_cast<std::size_t>(count));
        return static_cast<std::size_t>(count);
      }
      if (errno != EINTR) {
        into.resize(old);
        fail("read error: " + osReason(errno));
      }
    }
  }

  /// The whole file; throws InputError when it holds more than limit bytes (a regular file in
  /// /proc says 0 bytes and may hold any number, so the limit is checked while reading).
  std::string readAll(std::size_t limit = kMaxInputFileBytes) {
    std::string text;
    while (read(text, 1 << 16) > 0) {
      if (text.size() > limit) {
        fail("larger than " + std::to_string(limit) + " bytes, the most btit reads");
      }
    }
    return text;
  }

  /// Throws InputError("PATH: WHAT: complaint").
  [[noreturn]] void fail(const std::string& complaint) const {
    throw InputError(describeInput(path_, "", what_ + ": " + complaint));
  }

 private:
  std::string path_;
  std::string what_;
  int fd_ = -1;
  FileIdentity identity_;
};

/// The whole regular file at path (InputFile's checks and readAll's limit).
inline std::string readRegularFile(const std::string& path, const std::string& what,
                                   std::size_t limit = kMaxInputFileBytes) {
  InputFile file(path, what);
  return file.readAll(limit);
}

/// Writes size bytes to fd, whatever the number of write(2) calls it takes; false with errno
/// set when the file system refuses (ENOSPC, EIO, EDQUOT...).
inline bool writeAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t count = ::write(fd, data, size);
    if (count < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += count;
    size -= static_cast<std::size_t>(count);
  }
  return true;
}

/// The folder of path ("." when it has none).
inline std::string parentFolder(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

/// Refuses (InputError naming path) an output path that cannot become a regular file written
/// by writeFileAtomically: an existing directory, FIFO, device or socket (writing would block,
/// or a rename would replace a device node), a missing folder, a folder btit may not write.
/// Called before long work, so that a run is not wasted on an output it cannot write.
inline void checkOutputPath(const std::string& path, const std::string& what) {
  struct stat status {};
  if (::stat(path.c_str(), &status) == 0 && !S_ISREG(status.st_mode)) {
    throw InputError(describeInput(path, "",
                                   "cannot write the " + what + ": it is " +
                                       fileKind(status.st_mode) + ", not a regular file"));
  }
  const std::string folder = parentFolder(path);
  struct stat folderStatus {};
  if (::stat(folder.c_str(), &folderStatus) != 0) {
    throw InputError(describeInput(
        path, "",
        "cannot write the " + what + ": its folder '" + folder + "': " + osReason(errno)));
  }
  if (!S_ISDIR(folderStatus.st_mode)) {
    throw InputError(describeInput(
        path, "",
        "cannot write the " + what + ": '" + folder + "' is " + fileKind(folderStatus.st_mode)));
  }
  // access() also reports a read-only file system (EROFS).
  if (::access(folder.c_str(), W_OK) != 0) {
    throw InputError(describeInput(
        path, "", "cannot write the " + what + " in '" + folder + "': " + osReason(errno)));
  }
}

/// Writes text to path atomically: a temporary file in the same folder, written whole, synced
/// and renamed over path (then the folder synced). checkOutputPath's refusals apply; a write
/// the file system refuses (a full or read-only file system) is an InputError naming path and
/// the reason, with the temporary file removed and an existing path untouched.
inline void writeFileAtomically(const std::string& given, const std::string& text,
                                const std::string& what = "file") {
  // A symbolic link to a file is kept: the file it names is replaced.
  std::string path = given;
  struct stat link {};
  if (::lstat(given.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) {
    if (char* real = ::realpath(given.c_str(), nullptr)) {
      path = real;
      std::free(real);
    }
  }
  checkOutputPath(path, what);
  static std::atomic<unsigned> counter{0};
  const std::string temporary =
      parentFolder(path) + "/." + path.substr(path.find_last_of('/') + 1) + ".tmp-" +
      std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    throw InputError(describeInput(given, "", "cannot write the " + what + ": " + osReason(errno)));
  }
  int error = 0;
  if (!writeAll(fd, text.data(), text.size()) || ::fsync(fd) != 0) {
    error = errno;
  }
  if (::close(fd) != 0 && error == 0) {
    error = errno;
  }
  if (error == 0 && std::rename(temporary.c_str(), path.c_str()) != 0) {
    error = errno;
  }
  if (error != 0) {
    ::unlink(temporary.c_str());
    throw InputError(describeInput(given, "", "cannot write the " + what + ": " + osReason(error)));
  }
  // The rename is durable once the folder is synced; a file system that cannot sync a folder
  // (EINVAL) has nothing more to do.
  const int folder = ::open(parentFolder(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (folder >= 0) {
    ::fsync(folder);
    ::close(folder);
  }
}

}  // namespace btit
