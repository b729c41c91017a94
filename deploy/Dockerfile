# vsplan: one image for vsplan-server (the entrypoint), vsplan-robot and the
# vsplan CLI. One image rather than two: the three programs share all but a
# few hundred kilobytes of their runtime libraries (the planning math), a
# robot cell runs the server and its robots from the same release, and one
# image is one thing to build, scan and pin. Run another program with
# `--entrypoint vsplan-robot`.
#
#   podman build -f deploy/Dockerfile -t vsplan .        (from the repository root)
#   podman run --rm -p 8080:8080 vsplan
#
# The server listens on VSPLAN_HOST:VSPLAN_PORT (0.0.0.0:8080 here); every
# flag of `vsplan-server --help` is also an environment variable.

# ---------------------------------------------------------------- build
FROM debian:bookworm-slim AS build
# The same dependency script and CMake build as the README, without tests.
COPY deploy/install-deps.sh /src/deploy/install-deps.sh
RUN /src/deploy/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN VSPLAN_BUILD_DIR=/build VSPLAN_CMAKE_ARGS="-DVSPLAN_BUILD_TESTS=OFF -DVSPLAN_BUILD_BENCHMARKS=OFF" \
        /src/deploy/build.sh \
    && mkdir -p /out/bin \
    && for program in /build/service/vsplan-server /build/clients/vsplan /build/clients/robot/vsplan-robot; do \
         if [ -x "$program" ]; then cp "$program" /out/bin/; fi; done \
    && /src/deploy/runtime-packages.sh /out/bin/* > /out/runtime-packages.txt

# ---------------------------------------------------------------- runtime
FROM debian:bookworm-slim
COPY --from=build /out/runtime-packages.txt /tmp/runtime-packages.txt
COPY --from=build /out/bin/ /usr/local/bin/
# The runtime packages of the libraries the programs load, and nothing else:
# OpenCV's core libraries link libGLX, whose package pulls Mesa's drivers and
# LLVM (~200 MB) that no code path here ever loads. Every package installed
# beyond the base system and the list is removed again (dpkg, dependencies
# forced), and the build fails if a program then misses a library.
RUN dpkg-query -W -f='${Package}\n' | sort > /tmp/base-packages.txt \
    && apt-get update \
    && DEBIAN_FRONTEND=noninteractive xargs -a /tmp/runtime-packages.txt \
         apt-get install -y --no-install-recommends \
    && dpkg-query -W -f='${Package}\n' | sort \
       | comm -23 - /tmp/base-packages.txt | grep -vxF -f /tmp/runtime-packages.txt \
       | xargs -r dpkg --purge --force-depends \
    && if ldd /usr/local/bin/* | grep 'not found'; then exit 1; fi \
    && vsplan-server --help > /dev/null \
    && rm -rf /var/lib/apt/lists/* /tmp/*.txt \
    && useradd --system --uid 10001 --no-create-home --shell /usr/sbin/nologin vsplan
COPY api/openapi.yaml /usr/share/vsplan/openapi.yaml
COPY deploy/cyclonedds-loopback.xml /etc/vsplan/cyclonedds.xml
# The public scenarios (28 KB), for `vsplan-robot --sim` and `vsplan synth`
# in a demo cell (deploy/compose.yaml).
COPY tests/data/scenarios/ /usr/share/vsplan/scenarios/
ENV VSPLAN_HOST=0.0.0.0 \
    VSPLAN_PORT=8080 \
    CYCLONEDDS_URI=file:///etc/vsplan/cyclonedds.xml
USER 10001
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
    CMD vsplan health --server "http://127.0.0.1:${VSPLAN_PORT}"
ENTRYPOINT ["vsplan-server"]
