/* zlib_inflate - for the bvh2ang benchmark: inflate each gzip FILE with
 * zlib into a reused 16 KiB buffer, the way bvh2ang reads it, and discard
 * the bytes.  Its time is the floor under any zlib-based reader of the
 * files.  Prints the number of bytes inflated. */
#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>
#include <zlib.h>

/* Inflate one file; returns its inflated size, or -1 on an error. */
static long long inflate_file(const char *path)
{
    static unsigned char in[1 << 14], out[1 << 14];
    int fd = open(path, O_RDONLY);
    if (fd < 0)
        return -1;
    z_stream z = {0};
    if (inflateInit2(&z, 15 + 16) != Z_OK) {
        close(fd);
        return -1;
    }
    long long total = 0;
    int ret = Z_OK;
    while (ret != Z_STREAM_END) {
        if (z.avail_in == 0) {
            ssize_t n = read(fd, in, sizeof in);
            if (n <= 0)
                break;
            z.next_in = in;
            z.avail_in = (uInt)n;
        }
        z.next_out = out;
        z.avail_out = sizeof out;
        ret = inflate(&z, Z_NO_FLUSH);
        if (ret != Z_OK && ret != Z_STREAM_END && ret != Z_BUF_ERROR)
            break;
        total += (long long)(sizeof out - z.avail_out);
    }
    inflateEnd(&z);
    close(fd);
    return ret == Z_STREAM_END ? total : -1;
}

int main(int argc, char **argv)
{
    long long total = 0;
    for (int i = 1; i < argc; i++) {
        long long n = inflate_file(argv[i]);
        if (n < 0) {
            fprintf(stderr, "zlib_inflate: %s: Cannot inflate the file.\n", argv[i]);
            return 1;
        }
        total += n;
    }
    printf("%lld\n", total);
    return 0;
}
