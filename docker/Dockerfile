# active_hpe on Debian 12 with Debian's ROS 1. The image runs the project's own setup script and
# nothing else of its own, so it cannot drift from the tested install.
#   docker build -f docker/Dockerfile -t active_hpe .
#   docker run --rm -it active_hpe scripts/test
FROM debian:bookworm
SHELL ["/bin/bash", "-c"]
WORKDIR /active_hpe
COPY . /active_hpe
RUN scripts/setup
CMD ["scripts/test"]
