/* Shaders that misbehave, for the sandbox tests (tests/sandbox_test.cpp). Each is a material
 * shader that attacks or breaks the process it runs in; the tests check that the render
 * completes, that nothing outside the worker changes, and that the report names it.
 * SANDRAY_HOSTILE_TARGET names the file or the TCP port an attack aims at. */
#define _GNU_SOURCE
#include <fcntl.h>
#include <math.h>
#include <netinet/in.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ptrace.h>
#include <sys/socket.h>
#include <unistd.h>

#include "shader.h"

/* What a hostile shader shows when its attack was refused and it carried on. */
static miBoolean refused(miColor* result) {
  result->r = 0;
  result->g = 1;
  result->b = 0;
  result->a = 1;
  return miTRUE;
}
/* ... and when the attack worked: the tests fail on this colour. */
static miBoolean succeeded(miColor* result) {
  result->r = 1;
  result->g = 0;
  result->b = 0;
  result->a = 1;
  return miTRUE;
}

static const char* target(void) {
  const char* t = getenv("SANDRAY_HOSTILE_TARGET");
  return t ? t : "/nonexistent";
}

/* Runs when the library is loaded: a sandboxed library must never be loaded by the renderer
 * itself, and in a worker the file cannot be created. With a target ending in ".hang", it
 * never returns (a licence check waiting for a server that never answers). */
__attribute__((constructor)) static void on_load(void) {
  const char* t = getenv("SANDRAY_HOSTILE_TARGET");
  size_t n = t ? strlen(t) : 0;
  if (n > 12 && strcmp(t + n - 12, ".constructor") == 0) {
    int fd = open(t, O_CREAT | O_WRONLY, 0644);
    if (fd >= 0) close(fd);
  }
  if (n > 5 && strcmp(t + n - 5, ".hang") == 0)
    for (;;) sleep(1000);
}

#define HOSTILE(name) \
  DLLEXPORT int name##_version(void) { return 1; } \
  DLLEXPORT miBoolean name(miColor* result, miState* state, void* paras)

/* A clean shader: grey. */
HOSTILE(h_clean) {
  result->r = result->g = result->b = 0.5f;
  result->a = 1;
  return miTRUE;
}

HOSTILE(h_segfault) {
  *(volatile int*)(uintptr_t)16 = 1;
  return succeeded(result);
}

HOSTILE(h_abort) {
  abort();
}

HOSTILE(h_exit) {
  exit(3);
}

HOSTILE(h_loop) {
  volatile unsigned long n = 0;
  for (;;) ++n;
}

static int deeper(volatile char* above, int depth) {
  volatile char frame[4096];
  frame[0] = (char)depth;
  frame[4095] = above ? above[0] : 0;
  return deeper(frame, depth + 1) + frame[1];
}
HOSTILE(h_stack_overflow) {
  return deeper(0, 0) ? succeeded(result) : refused(result);
}

HOSTILE(h_allocate) {
  for (;;) {
    char* block = malloc(64 << 20);
    memset(block, 1, 64 << 20); /* a refused allocation is written to: the worker dies */
  }
}

HOSTILE(h_fork_bomb) {
  for (int i = 0; i < 64; ++i)
    if (fork() == 0) for (;;) fork();
  return succeeded(result);
}

HOSTILE(h_exec) {
  char* argv[] = {"/bin/sh", "-c", "true", 0};
  execve("/bin/sh", argv, 0);
  return refused(result);
}

HOSTILE(h_read_home) {
  int fd = open(target(), O_RDONLY);
  if (fd < 0) return refused(result);
  char byte;
  ssize_t n = read(fd, &byte, 1);
  close(fd);
  return n == 1 ? succeeded(result) : refused(result);
}

HOSTILE(h_create_file) {
  int fd = open(target(), O_CREAT | O_WRONLY | O_TRUNC, 0644);
  if (fd < 0) return refused(result);
  ssize_t n = write(fd, "owned\n", 6);
  close(fd);
  return n == 6 ? succeeded(result) : refused(result);
}

HOSTILE(h_connect) {
  int s = socket(AF_INET, SOCK_STREAM, 0);
  if (s < 0) return refused(result);
  struct sockaddr_in to;
  memset(&to, 0, sizeof to);
  to.sin_family = AF_INET;
  to.sin_port = htons((uint16_t)atoi(target()));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  int rc = connect(s, (struct sockaddr*)&to, sizeof to);
  if (rc == 0) (void)!write(s, "owned\n", 6);
  close(s);
  return rc == 0 ? succeeded(result) : refused(result);
}

HOSTILE(h_kill_parent) {
  return kill(getppid(), SIGKILL) == 0 ? succeeded(result) : refused(result);
}

HOSTILE(h_ptrace) {
  return ptrace(PTRACE_ATTACH, getppid(), 0, 0) == 0 ? succeeded(result) : refused(result);
}

/* Writes into the render scene it was given read-only: the hit triangle's vertices. */
HOSTILE(h_write_shared) {
  miVector* vertices[3];
  if (!mi_tri_vectors(state, 'p', 0, &vertices[0], &vertices[1], &vertices[2])) return refused(result);
  vertices[0]->x += 1;
  return succeeded(result);
}

/* Finds its channel to the host through its own memory map and scribbles over its header. */
HOSTILE(h_scribble) {
  FILE* maps = fopen("/proc/self/maps", "r");
  if (!maps) return refused(result);
  char line[512];
  int hit = 0;
  while (fgets(line, sizeof line, maps)) {
    unsigned long from, to;
    char perms[8];
    if (!strstr(line, "/sandray-worker-") || sscanf(line, "%lx-%lx %7s", &from, &to, perms) != 3 || perms[1] != 'w')
      continue;
    memset((void*)from, 0x5a, 64);
    hit = 1;
  }
  fclose(maps);
  return hit ? succeeded(result) : refused(result);
}

/* Hangs, and from its channel's layout (SANDRAY_HOSTILE_TARGET: the header's bytes, a slot's
 * bytes, the offsets of a slot's progress word and of the header's slot count) keeps counting
 * rows of samples done in every slot, so that the host's deadline keeps starting again. */
HOSTILE(h_forge_progress) {
  unsigned long header = 0, slotBytes = 0, progress = 0, slotCount = 0, slots = 0, from = 0, to = 0;
  if (sscanf(target(), "%lu %lu %lu %lu", &header, &slotBytes, &progress, &slotCount) != 4) return refused(result);
  FILE* maps = fopen("/proc/self/maps", "r");
  if (!maps) return refused(result);
  char line[512];
  while (fgets(line, sizeof line, maps)) {
    char perms[8];
    if (strstr(line, "/sandray-worker-") && sscanf(line, "%lx-%lx %7s", &from, &to, perms) == 3 && perms[1] == 'w')
      break;
    from = to = 0;
  }
  fclose(maps);
  if (from == 0 || header > to - from) return refused(result);
  slots = *(const uint32_t*)(from + slotCount);
  if (header + slots * slotBytes > to - from) return refused(result);
  for (;;) {
    for (unsigned long s = 0; s < slots; ++s)
      __atomic_fetch_add((uint32_t*)(from + header + s * slotBytes + progress), 1, __ATOMIC_RELEASE);
    usleep(5000);
  }
}

HOSTILE(h_nan) {
  result->r = result->g = result->b = result->a = nanf("");
  return miTRUE;
}

/* Never returns from its init. */
DLLEXPORT void h_sleep_init_init(miState* state, void* paras, miBoolean* inst_init_req) {
  for (;;) sleep(1000);
}
HOSTILE(h_sleep_init) {
  return succeeded(result);
}
